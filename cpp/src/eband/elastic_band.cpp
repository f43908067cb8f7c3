#include "appld/eband/elastic_band.hpp"

#include <cmath>

namespace appld::eband {

namespace {

constexpr int kMaxFillDepth = 32;

double dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
double dot(const BandForce& a, const BandForce& b) {
  return a.x * b.x + a.y * b.y + a.torque * b.torque;
}
double norm(const BandForce& f) { return std::sqrt(dot(f, f)); }
// eband's normalize_angle. Headings and their differences are nearly always in range
// already (a navfn plan's are all 0); only the others pay for the fmod.
double wrapAngle(double a) { return (a > -M_PI && a <= M_PI) ? a : normalizeAngle(a); }

}  // namespace

BandOptimizer::BandOptimizer(const EbandFixedConfig& config, const BubbleSizer& sizer,
                             const Costmap& map, double internal_force_gain,
                             double external_force_gain, double circumscribed_radius)
    : config_(config),
      sizer_(sizer),
      map_(map),
      internal_gain_(internal_force_gain),
      external_gain_(external_force_gain),
      circumscribed_radius_(circumscribed_radius) {
  if (!(circumscribed_radius > 0.0) || !std::isfinite(circumscribed_radius))
    throw Error("e-band: the footprint's circumscribed radius must be positive and finite");
}

bool BandOptimizer::overlap(const Bubble& a, const Bubble& b) const {
  return dist(a.center, b.center) <
         config_.eband_min_relative_overlap * (a.expansion + b.expansion);
}

Bubble BandOptimizer::interpolate(const Bubble& a, const Bubble& b) const {
  Bubble mid;
  mid.center = {(a.center.x + b.center.x) / 2.0, (a.center.y + b.center.y) / 2.0};
  mid.theta = wrapAngle(a.theta + wrapAngle(b.theta - a.theta) / 2.0);
  mid.expansion = expansion(mid.center);
  return mid;
}

bool BandOptimizer::refine(std::vector<Bubble>& band) {
  if (band.size() < 2) {
    failure_ = "band has fewer than two bubbles";
    return false;
  }
  // Worked on a copy: eband's refineBand only hands back a band that refined fully.
  refined_ = band;
  std::size_t e = refined_.size() - 1;
  if (!removeAndFill(refined_, 0, e)) return false;
  band.swap(refined_);
  return true;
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
  const Bubble mid = interpolate(band[s], band[e]);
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
  const Bubble mid = interpolate(a, b);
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
    const double e = expansion(b.center);
    if (e == 0.0) {
      failure_ = "bubble in collision (lethal or inscribed cell)";
      return false;
    }
    b.expansion = e;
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

BandForce BandOptimizer::difference(const Bubble& a, const Bubble& b) const {
  return {b.center.x - a.center.x, b.center.y - a.center.y,
          wrapAngle(b.theta - a.theta) * circumscribed_radius_};
}

BandForce BandOptimizer::internalForce(const std::vector<Bubble>& band, std::size_t i,
                                       const Bubble& bubble) const {
  const BandForce to_prev = difference(bubble, band[i - 1]);
  const BandForce to_next = difference(bubble, band[i + 1]);
  // Divided by the planar distances only: eband's calcBubbleDistance ignores heading.
  double d1 = dist(bubble.center, band[i - 1].center);
  double d2 = dist(bubble.center, band[i + 1].center);
  // Coincident neighbours contribute nothing rather than dividing by ~0.
  if (d1 <= config_.eband_tiny_bubble_distance) d1 = 1e6;
  if (d2 <= config_.eband_tiny_bubble_distance) d2 = 1e6;
  const double k = internal_gain_;
  return {k * (to_prev.x / d1 + to_next.x / d2), k * (to_prev.y / d1 + to_next.y / d2),
          k * (to_prev.torque / d1 + to_next.torque / d2)};
}

BandForce BandOptimizer::externalForce(const Bubble& bubble) const {
  const double e = bubble.expansion;
  const double h =
      e <= config_.eband_tiny_bubble_expansion ? config_.eband_tiny_bubble_expansion : e;
  const Point2 c = bubble.center;
  const double xp = expansion({c.x + e, c.y});
  const double xm = expansion({c.x - e, c.y});
  const double yp = expansion({c.x, c.y + e});
  const double ym = expansion({c.x, c.y - e});
  return {-external_gain_ * (xm - xp) / (2.0 * h), -external_gain_ * (ym - yp) / (2.0 * h), 0.0};
}

BandForce BandOptimizer::forceAt(const std::vector<Bubble>& band, std::size_t i,
                                 const Bubble& bubble) const {
  const BandForce fi = internalForce(band, i, bubble);
  const BandForce fe = externalForce(bubble);
  BandForce f{fi.x + fe.x, fi.y + fe.y, fi.torque + fe.torque};
  // Only the part normal to the band (in eband's 3-D sense) moves a bubble: sliding along
  // it would just redistribute bubbles, which refinement handles.
  const BandForce dir = difference(band[i + 1], band[i - 1]);
  const double dd = dot(dir, dir);
  if (dd > 0.0) {
    const double k = dot(f, dir) / dd;
    f = {f.x - k * dir.x, f.y - k * dir.y, f.torque - k * dir.torque};
  }
  return f;
}

double BandOptimizer::oldForceNorm(const BandForce& f) const {
  if (config_.true_overshoot_norm) return norm(f);
  return std::sqrt(f.x * f.x + f.x * f.x + f.torque * f.torque);
}

bool BandOptimizer::overshoots(const BandForce& before, const BandForce& after) const {
  if (!(dot(after, before) < 0.0)) return false;
  const double after_abs = norm(after);
  return after_abs > config_.eband_equilibrium_relative_overshoot * oldForceNorm(before) &&
         after_abs > config_.eband_significant_force_lower_bound;
}

Bubble BandOptimizer::displaced(const Bubble& b, const Pose2D& step) const {
  Bubble moved;
  moved.center = {b.center.x + step.x, b.center.y + step.y};
  moved.theta = wrapAngle(b.theta + step.theta);
  moved.expansion = expansion(moved.center);
  return moved;
}

void BandOptimizer::applyForce(std::vector<Bubble>& band, std::size_t i, const BandForce& force) {
  const Bubble& old = band[i];
  // Step size: the bubble's own expansion, so a bubble never jumps out of its free disc;
  // the torque turns the heading by the same fraction of r_c.
  const Pose2D jump{old.expansion * force.x, old.expansion * force.y,
                    wrapAngle(old.expansion / circumscribed_radius_ * force.torque)};
  Bubble moved = displaced(old, jump);
  if (moved.expansion <= config_.eband_tiny_bubble_expansion) return;  // would collide: keep

  if (overshoots(force, forceAt(band, i, moved))) {
    // Jumped over the equilibrium with a still significant force: search back.
    Bubble current = old;
    const Pose2D half{0.5 * jump.x, 0.5 * jump.y, 0.5 * jump.theta};
    if (approachEquilibrium(band, i, current, force, half, 0)) moved = current;
  }
  // The moved bubble must still be connectable to both neighbours.
  if (!overlap(band[i - 1], moved) && !canFill(band[i - 1], moved, 0)) return;
  if (!overlap(moved, band[i + 1]) && !canFill(moved, band[i + 1], 0)) return;
  band[i] = moved;
}

bool BandOptimizer::approachEquilibrium(const std::vector<Bubble>& band, std::size_t i,
                                        Bubble& current, const BandForce& current_force,
                                        const Pose2D& step, int depth) {
  ++work_.equilibrium_steps;
  Bubble next = displaced(current, step);
  if (next.expansion == 0.0) return false;
  const BandForce next_force = forceAt(band, i, next);
  current = next;
  if (depth >= config_.eband_equilibrium_approx_max_recursion_depth) return true;

  // Overshot again: half a step back; still short of the equilibrium: half a step on.
  // A reversal too small to count as an overshoot ends the search where it is.
  const bool reversed = dot(next_force, current_force) < 0.0;
  if (reversed && !overshoots(current_force, next_force)) return true;
  const double k = reversed ? -0.5 : 0.5;
  Bubble deeper = next;
  if (approachEquilibrium(band, i, deeper, next_force, {k * step.x, k * step.y, k * step.theta},
                          depth + 1))
    current = deeper;
  return true;
}

bool BandOptimizer::connectFront(std::vector<Bubble>& band, const Bubble& robot) {
  for (std::size_t k = band.size(); k-- > 0;) {
    if (overlap(robot, band[k])) {
      // Bubbles before k are behind the robot: prune them.
      band.erase(band.begin(), band.begin() + static_cast<std::ptrdiff_t>(k));
      band.insert(band.begin(), robot);
      return true;
    }
  }
  band.insert(band.begin(), robot);
  if (band.size() < 2) return true;
  std::size_t e = 1;
  if (!fillGap(band, 0, e)) {
    failure_ = "robot cannot be connected to the band";
    return false;
  }
  return true;
}

bool BandOptimizer::appendBack(std::vector<Bubble>& band, const std::vector<Bubble>& bubbles) {
  if (bubbles.empty()) return true;
  if (band.empty()) {
    band = bubbles;
    return true;
  }
  for (std::size_t k = 0; k + 1 < band.size(); ++k) {
    if (overlap(bubbles.front(), band[k])) {
      band.resize(k + 1);
      band.insert(band.end(), bubbles.begin(), bubbles.end());
      return true;
    }
  }
  const std::size_t s = band.size() - 1;
  band.insert(band.end(), bubbles.begin(), bubbles.end());
  std::size_t e = s + 1;
  if (!fillGap(band, s, e)) {
    failure_ = "new path points cannot be connected to the band";
    return false;
  }
  return true;
}

}  // namespace appld::eband
