#include "appld/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace appld {

namespace {

double pointSegmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const double vx = b.x - a.x, vy = b.y - a.y;
  const double len2 = vx * vx + vy * vy;
  double t = len2 > 0 ? ((p.x - a.x) * vx + (p.y - a.y) * vy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * vx), p.y - (a.y + t * vy));
}

}  // namespace

Footprint::Footprint(std::vector<Point2> polygon) : polygon_(std::move(polygon)) {
  if (polygon_.size() < 3) throw Error("footprint: a polygon needs at least 3 vertices");
  inscribed_ = INFINITY;
  circumscribed_ = 0.0;
  const Point2 origin{0.0, 0.0};
  for (std::size_t i = 0; i < polygon_.size(); ++i) {
    const Point2& a = polygon_[i];
    const Point2& b = polygon_[(i + 1) % polygon_.size()];
    inscribed_ = std::min(inscribed_, pointSegmentDistance(origin, a, b));
    circumscribed_ = std::max(circumscribed_, std::hypot(a.x, a.y));
  }
  if (!contains(origin)) throw Error("footprint: the robot's centre must lie inside the polygon");
}

Footprint Footprint::jackal() { return jackalBody().padded(0.1); }

Footprint Footprint::jackalBody() {
  return Footprint({{0.21, 0.165}, {0.21, -0.165}, {-0.21, -0.165}, {-0.21, 0.165}});
}

Footprint Footprint::circle(double radius, int sides) {
  std::vector<Point2> poly;
  for (int i = 0; i < sides; ++i) {
    const double a = 2.0 * M_PI * i / sides;
    poly.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return Footprint(poly);
}

Footprint Footprint::padded(double padding) const {
  std::vector<Point2> out = polygon_;
  for (Point2& p : out) {
    p.x += (p.x > 0 ? padding : (p.x < 0 ? -padding : 0.0));
    p.y += (p.y > 0 ? padding : (p.y < 0 ? -padding : 0.0));
  }
  return Footprint(out);
}

std::vector<Point2> Footprint::at(const Pose2D& pose) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::vector<Point2> out;
  out.reserve(polygon_.size());
  for (const Point2& p : polygon_)
    out.push_back({pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y});
  return out;
}

bool Footprint::contains(const Point2& p) const {
  bool inside = false;
  for (std::size_t i = 0, j = polygon_.size() - 1; i < polygon_.size(); j = i++) {
    const Point2& a = polygon_[i];
    const Point2& b = polygon_[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace appld
