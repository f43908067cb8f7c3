#include "appld/eband/elastic_band.hpp"

#include <cmath>

namespace appld::eband {

namespace {

constexpr int kMaxFillDepth = 32;

Point2 add(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
Point2 sub(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 scale(Point2 a, double k) { return {a.x * k, a.y * k}; }
double dot(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
double norm(Point2 a) { return std::sqrt(dot(a, a)); }
double dist(Point2 a, Point2 b) { return norm(sub(a, b)); }
Point2 midpoint(Point2 a, Point2 b) { return {(a.x + b.x) / 2.0, (a.y + b.y) / 2.0}; }

}  // namespace

BandOptimizer::BandOptimizer(const EbandFixedConfig& config, const BubbleSizer& sizer,
                             const Costmap& map, double internal_force_gain,
                             double external_force_gain)
    : config_(config),
      sizer_(sizer),
      map_(map),
      internal_gain_(internal_force_gain),
      external_gain_(external_force_gain) {}

bool BandOptimizer::overlap(const Bubble& a, const Bubble& b) const {
  return dist(a.center, b.center) <
         config_.eband_min_relative_overlap * (a.expansion + b.expansion);
}

bool BandOptimizer::refine(std::vector<Bubble>& band) {
  if (band.size() < 2) {
    failure_ = "band has fewer than two bubbles";
    return false;
  }
  std::size_t e = band.size() - 1;
  return removeAndFill(band, 0, e);
}

bool BandOptimizer::removeAndFill(std::vector<Bubble>& band, std::size_t s, std::size_t& e) {
  if (overlap(band[s], band[e])) {
    // Everything strictly between two overlapping bubbles is redundant.
    if (s + 1 < e) {
      band.erase(band.begin() + static_cast<std::ptrdiff_t>(s + 1),
                 band.begin() + static_cast<std::ptrdiff_t>(e));
      e = s + 1;
    }
    return true;
  }
  if (s + 1 < e) {
    std::size_t mid = s + (e - s) / 2;
    const std::size_t right = e - mid;
    if (!removeAndFill(band, s, mid)) return false;
    e = mid + right;
    if (!removeAndFill(band, mid, e)) return false;
    // Each half is free of redundancy on its own; the middle bubble may still be.
    if (overlap(band[mid - 1], band[mid + 1])) {
      band.erase(band.begin() + static_cast<std::ptrdiff_t>(mid));
      e -= 1;
    }
    return true;
  }
  return fillGap(band, s, e);
}

bool BandOptimizer::fillGap(std::vector<Bubble>& band, std::size_t s, std::size_t& e) {
  if (band.size() >= static_cast<std::size_t>(config_.max_bubbles)) {
    failure_ = "band grew beyond max_bubbles while filling a gap";
    return false;
  }
  Bubble mid{midpoint(band[s].center, band[e].center), 0.0};
  mid.expansion = expansion(mid.center);
  if (mid.expansion <= config_.eband_tiny_bubble_expansion) {
    failure_ = "gap in the band cannot be filled (obstacle between bubbles)";
    return false;
  }
  band.insert(band.begin() + static_cast<std::ptrdiff_t>(e), mid);
  std::size_t t = s + 1;
  e = s + 2;
  if (!overlap(band[s], band[t])) {
    if (!fillGap(band, s, t)) return false;
    e = t + 1;
  }
  if (!overlap(band[t], band[e])) {
    if (!fillGap(band, t, e)) return false;
  }
  return true;
}

bool BandOptimizer::canFill(const Bubble& a, const Bubble& b, int depth) const {
  if (depth > kMaxFillDepth) return false;
  Bubble mid{midpoint(a.center, b.center), 0.0};
  mid.expansion = expansion(mid.center);
  if (mid.expansion <= config_.eband_tiny_bubble_expansion) return false;
  if (!overlap(a, mid) && !canFill(a, mid, depth + 1)) return false;
  if (!overlap(mid, b) && !canFill(mid, b, depth + 1)) return false;
  return true;
}

bool BandOptimizer::optimize(std::vector<Bubble>& band) {
  if (band.empty()) {
    failure_ = "band is empty";
    return false;
  }
  for (Bubble& b : band) {
    b.expansion = expansion(b.center);
    if (b.expansion == 0.0) {
      failure_ = "bubble in collision (lethal or inscribed cell)";
      return false;
    }
  }
  if (!refine(band)) return false;
  scratch_ = band;
  for (int k = 0; k < config_.num_iterations_eband_optimization; ++k) {
    ++work_.passes;
    modify(scratch_);
    if (!refine(scratch_)) return false;
  }
  band.swap(scratch_);
  return true;
}

void BandOptimizer::modify(std::vector<Bubble>& band) {
  if (band.size() <= 2) return;
  const std::size_t last = band.size() - 1;
  std::size_t i = 1;
  bool forward = true;
  while (i > 0 && i < last) {
    ++work_.bubble_updates;
    applyForce(band, i, forceAt(band, i, band[i]));
    if (forward) {
      ++i;
      if (i == last) {
        // Turn around: the last inner bubble is visited again on the way back.
        forward = false;
        --i;
      }
    } else {
      --i;
    }
  }
}

Point2 BandOptimizer::internalForce(const std::vector<Bubble>& band, std::size_t i,
                                    Point2 p) const {
  const Point2 to_prev = sub(band[i - 1].center, p);
  const Point2 to_next = sub(band[i + 1].center, p);
  double d1 = norm(to_prev);
  double d2 = norm(to_next);
  // Coincident neighbours contribute nothing rather than dividing by ~0.
  if (d1 <= config_.eband_tiny_bubble_distance) d1 = 1e6;
  if (d2 <= config_.eband_tiny_bubble_distance) d2 = 1e6;
  return scale(add(scale(to_prev, 1.0 / d1), scale(to_next, 1.0 / d2)), internal_gain_);
}

Point2 BandOptimizer::externalForce(const Bubble& bubble) const {
  const double e = bubble.expansion;
  const double h =
      e <= config_.eband_tiny_bubble_expansion ? config_.eband_tiny_bubble_expansion : e;
  const Point2 c = bubble.center;
  const double xp = expansion({c.x + e, c.y});
  const double xm = expansion({c.x - e, c.y});
  const double yp = expansion({c.x, c.y + e});
  const double ym = expansion({c.x, c.y - e});
  return {-external_gain_ * (xm - xp) / (2.0 * h), -external_gain_ * (ym - yp) / (2.0 * h)};
}

Point2 BandOptimizer::forceAt(const std::vector<Bubble>& band, std::size_t i,
                              const Bubble& bubble) const {
  Point2 f = add(internalForce(band, i, bubble.center), externalForce(bubble));
  // Only the component normal to the band moves a bubble: sliding along the band would
  // just redistribute bubbles, which refinement handles.
  const Point2 dir = sub(band[i + 1].center, band[i - 1].center);
  const double dd = dot(dir, dir);
  if (dd > 0.0) f = sub(f, scale(dir, dot(f, dir) / dd));
  return f;
}

void BandOptimizer::applyForce(std::vector<Bubble>& band, std::size_t i, Point2 force) {
  const Bubble& old = band[i];
  // Step size: the bubble's own expansion, so a bubble never jumps out of its free disc.
  const Point2 jump = scale(force, old.expansion);
  Bubble moved{add(old.center, jump), 0.0};
  moved.expansion = expansion(moved.center);
  if (moved.expansion <= config_.eband_tiny_bubble_expansion) return;  // would collide: keep

  const Point2 new_force = forceAt(band, i, moved);
  if (dot(new_force, force) < 0.0) {
    const double new_abs = norm(new_force);
    if (new_abs > config_.eband_equilibrium_relative_overshoot * norm(force) &&
        new_abs > config_.eband_significant_force_lower_bound) {
      // Jumped over the equilibrium with a still significant force: search back.
      Bubble current = old;
      if (approachEquilibrium(band, i, current, force, scale(jump, 0.5), 0)) moved = current;
    }
  }
  // The moved bubble must still be connectable to both neighbours.
  if (!overlap(band[i - 1], moved) && !canFill(band[i - 1], moved, 0)) return;
  if (!overlap(moved, band[i + 1]) && !canFill(moved, band[i + 1], 0)) return;
  band[i] = moved;
}

bool BandOptimizer::approachEquilibrium(const std::vector<Bubble>& band, std::size_t i,
                                        Bubble& current, Point2 current_force, Point2 step,
                                        int depth) {
  ++work_.equilibrium_steps;
  Bubble next{add(current.center, step), 0.0};
  next.expansion = expansion(next.center);
  if (next.expansion == 0.0) return false;
  const Point2 next_force = forceAt(band, i, next);
  current = next;
  if (depth >= config_.eband_equilibrium_approx_max_recursion_depth) return true;

  if (dot(next_force, current_force) < 0.0) {
    const double next_abs = norm(next_force);
    if (next_abs > config_.eband_equilibrium_relative_overshoot * norm(current_force) &&
        next_abs > config_.eband_significant_force_lower_bound) {
      // Overshot again: half a step back.
      Bubble deeper = next;
      if (approachEquilibrium(band, i, deeper, next_force, scale(step, -0.5), depth + 1))
        current = deeper;
    }
  } else {
    // Still short of the equilibrium: half a step further.
    Bubble deeper = next;
    if (approachEquilibrium(band, i, deeper, next_force, scale(step, 0.5), depth + 1))
      current = deeper;
  }
  return true;
}

bool BandOptimizer::connectFront(std::vector<Bubble>& band, Point2 robot) {
  const Bubble r{robot, 0.0};
  for (std::size_t k = band.size(); k-- > 0;) {
    if (overlap(r, band[k])) {
      // Bubbles before k are behind the robot: prune them.
      band.erase(band.begin(), band.begin() + static_cast<std::ptrdiff_t>(k));
      band.insert(band.begin(), r);
      return true;
    }
  }
  band.insert(band.begin(), r);
  if (band.size() < 2) return true;
  std::size_t e = 1;
  if (!fillGap(band, 0, e)) {
    failure_ = "robot cannot be connected to the band";
    return false;
  }
  return true;
}

bool BandOptimizer::appendBack(std::vector<Bubble>& band, const std::vector<Point2>& points) {
  if (points.empty()) return true;
  if (band.empty()) {
    for (const Point2& p : points) band.push_back({p, 0.0});
    return true;
  }
  const Bubble first{points.front(), 0.0};
  for (std::size_t k = 0; k + 1 < band.size(); ++k) {
    if (overlap(first, band[k])) {
      band.resize(k + 1);
      for (const Point2& p : points) band.push_back({p, 0.0});
      return true;
    }
  }
  const std::size_t s = band.size() - 1;
  for (const Point2& p : points) band.push_back({p, 0.0});
  std::size_t e = s + 1;
  if (!fillGap(band, s, e)) {
    failure_ = "new path points cannot be connected to the band";
    return false;
  }
  return true;
}

}  // namespace appld::eband
