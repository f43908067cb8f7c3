#include "appld/eband/eband_planner.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

namespace appld::eband {

namespace {

struct Window {
  std::size_t start;
  std::size_t end;  // one past the last point
};

// The first run of path points, searching from `from`, that lie within half the
// costmap's larger side of the robot and inside the grid.
Window pathWindow(const std::vector<Point2>& path, std::size_t from, const Costmap& map,
                  Point2 robot) {
  const double half = std::max(map.width(), map.height()) * map.resolution() / 2.0;
  const double limit = half * half;
  auto inside = [&](const Point2& p) {
    const double dx = p.x - robot.x, dy = p.y - robot.y;
    int cx, cy;
    return dx * dx + dy * dy < limit && map.worldToCell(p.x, p.y, cx, cy);
  };
  std::size_t s = std::min(from, path.size());
  while (s < path.size() && !inside(path[s])) ++s;
  std::size_t e = s;
  while (e < path.size() && inside(path[e])) ++e;
  return {s, e};
}

bool samePath(const std::vector<Point2>& a, const std::vector<Point2>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x != b[i].x || a[i].y != b[i].y) return false;
  }
  return true;
}

// The plan's pose headings: the frame's when it has them, else those of a navfn or
// global_planner plan, identity orientations with the goal pose appended at the end.
void planHeadings(const PlanningFrame& frame, std::vector<double>& out) {
  const std::size_t n = frame.path->size();
  if (frame.headings != nullptr && frame.headings->size() == n) {
    out = *frame.headings;
    return;
  }
  out.assign(n, 0.0);
  out.back() = frame.goal.theta;
}

}  // namespace

EbandPlanner::EbandPlanner(const EbandFixedConfig& config, const Footprint& footprint,
                           const std::vector<ParamSpec>& spec)
    : config_(config),
      footprint_(footprint),
      spec_(spec),
      params_(EbandParams::fromVector(defaultParams(spec_), spec_)),
      values_(params_.toVector()),
      controller_(config) {}

void EbandPlanner::setParams(const std::vector<double>& values) {
  params_ = EbandParams::fromVector(values, spec_);
  values_ = values;
}

void EbandPlanner::reset() {
  band_.clear();
  path_.clear();
  headings_.clear();
  have_band_ = false;
  window_start_ = window_end_ = 0;
  controller_.reset();
}

const BubbleSizer& EbandPlanner::sizerFor(const Costmap& map) {
  if (!sizer_ || sizer_weight_ != params_.costmap_weight || sizer_resolution_ != map.resolution()) {
    const InflationModel inflation(
        {footprint_.inscribedRadius(), config_.inflation_radius, config_.cost_scaling_factor},
        map.resolution());
    sizer_ = std::make_unique<BubbleSizer>(inflation, params_.costmap_weight);
    sizer_weight_ = params_.costmap_weight;
    sizer_resolution_ = map.resolution();
  }
  return *sizer_;
}

PlanResult EbandPlanner::fail(PlanResult& result, const char* reason) {
  // As move_base would after a controller failure, the next cycle starts from a new plan.
  have_band_ = false;
  controller_.reset();
  result.valid = false;
  result.goal_reached = false;
  result.cmd = {0.0, 0.0};
  result.reason = reason;
  return result;
}

Bubble EbandPlanner::pathBubble(const BandOptimizer& opt, std::size_t i) const {
  return {path_[i], opt.expansion(path_[i]), normalizeAngle(headings_[i])};
}

bool EbandPlanner::setPlan(BandOptimizer& opt, const Costmap& map, const Bubble& robot,
                           PlanResult& result) {
  const Window w = pathWindow(path_, 0, map, robot.center);
  if (w.start == w.end) {
    fail(result, "global path does not enter the local costmap");
    return false;
  }
  band_.clear();
  for (std::size_t i = w.start; i < w.end; ++i) {
    const Bubble b = pathBubble(opt, i);
    if (b.expansion <= 0.0) {
      fail(result, "global path in collision in the local costmap");
      return false;
    }
    band_.push_back(b);
  }
  if (band_.size() == 1) band_.insert(band_.begin(), robot);
  if (!opt.refine(band_)) {
    fail(result, opt.failure());
    return false;
  }
  // eband's setPlan then optimises the band in place once and ignores the outcome: after
  // a failure the band stays as the optimisation left it (resized and refined).
  opt.optimize(band_);
  window_start_ = w.start;
  window_end_ = w.end;
  have_band_ = true;
  return true;
}

PlanResult EbandPlanner::plan(const PlanningFrame& frame, const Pose2D& pose,
                              const Velocity& velocity) {
  (void)velocity;  // the differential-drive law does not use odometry
  PlanResult result;
  if (frame.costmap == nullptr || frame.costmap->width() <= 0 || frame.costmap->height() <= 0 ||
      !(frame.costmap->resolution() > 0.0)) {
    return fail(result, "no costmap");
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    return fail(result, "pose is not finite");
  }
  if (frame.path == nullptr || frame.path->empty()) return fail(result, "empty global path");
  for (const Point2& p : *frame.path) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return fail(result, "global path is not finite");
  }
  try {
    const Costmap& map = *frame.costmap;
    const BubbleSizer& sizer = sizerFor(map);
    sizer.resetLookups();
    BandOptimizer opt(config_, sizer, map, params_.eband_internal_force_gain,
                      params_.eband_external_force_gain, footprint_.circumscribedRadius());
    auto finish = [&]() {
      result.work.band_iterations = opt.work().passes;
      result.work.steps = opt.work().bubble_updates + opt.work().equilibrium_steps;
      result.work.footprint_checks = sizer.lookups();
      result.work.bubbles = static_cast<std::int64_t>(band_.size());
    };
    // The robot's bubble carries its heading and real expansion (eband's addFrames).
    const Bubble robot{
        {pose.x, pose.y}, opt.expansion({pose.x, pose.y}), normalizeAngle(pose.theta)};
    planHeadings(frame, new_headings_);

    if (!have_band_ || !samePath(path_, *frame.path) || headings_ != new_headings_) {
      path_ = *frame.path;
      headings_.swap(new_headings_);
      if (!setPlan(opt, map, robot, result)) {
        finish();
        return result;
      }
    }
    // The robot must not stand in inscribed space (eband's addFrames rejects the pose).
    if (robot.expansion <= 0.0) {
      fail(result, "robot pose in collision (lethal or inscribed cell)");
      finish();
      return result;
    }
    if (!opt.connectFront(band_, robot)) {
      fail(result, opt.failure());
      finish();
      return result;
    }
    // Path points that entered the moving window since the last cycle.
    const Window w = pathWindow(path_, window_start_, map, robot.center);
    if (w.start == w.end) {
      fail(result, "global path does not enter the local costmap");
      finish();
      return result;
    }
    window_start_ = w.start;
    if (w.end > window_end_) {
      new_bubbles_.clear();
      for (std::size_t i = std::max(window_end_, w.start); i < w.end; ++i) {
        new_bubbles_.push_back(pathBubble(opt, i));
        if (new_bubbles_.back().expansion <= 0.0) {
          fail(result, "global path in collision in the local costmap");
          finish();
          return result;
        }
      }
      if (!opt.appendBack(band_, new_bubbles_)) {
        fail(result, opt.failure());
        finish();
        return result;
      }
      window_end_ = w.end;
    }
    if (!opt.optimize(band_)) {
      fail(result, opt.failure());
      finish();
      return result;
    }
    const ControlOutput out = controller_.compute(band_, params_.max_vel_lin, params_.max_vel_th);
    finish();
    if (!out.valid) return fail(result, "band has fewer than two bubbles");
    result.valid = true;
    result.cmd = out.cmd;
    result.goal_reached = out.goal_reached;
    result.reason = out.goal_reached ? "goal reached" : "";
    return result;
  } catch (const std::exception&) {
    return fail(result, "internal error in the e-band planner");
  }
}

}  // namespace appld::eband
