#include "appld/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <utility>

#include "appld/dwa/dwa_planner.hpp"
#include "appld/global_planner.hpp"
#include "appld/move_base.hpp"

namespace appld {

const char* outcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::Success:
      return "success";
    case Outcome::Collision:
      return "collision";
    case Outcome::Stuck:
      return "stuck";
    case Outcome::Timeout:
      return "timeout";
    case Outcome::Aborted:
      return "aborted";
  }
  return "unknown";
}

const char* globalMapName(GlobalMap map) {
  switch (map) {
    case GlobalMap::Known:
      return "known";
    case GlobalMap::Sensed:
      return "sensed";
  }
  return "unknown";
}

namespace {

// The compute jitter draws from the run's seed as the scan noise does; the salt keeps
// the two streams apart.
constexpr std::uint64_t kJitterSeedSalt = 0xA5A5A5A5ull;
// Scan k's noise seed is seed * stride + tick: a prime stride above a run's tick count
// (5.5 h at 50 Hz) gives every (seed, tick) its own noise.
constexpr std::uint64_t kScanSeedStride = 1000003ull;

// move_base's kept global plan: replanned from the robot's pose at planner_frequency
// (and after a cycle without a valid command, when move_base falls back to PLANNING),
// pruned by the local planner in between.
struct KeptPlan {
  std::vector<Point2> points;
  bool valid = false;
  bool replan = true;
  double planned_at = -std::numeric_limits<double>::infinity();

  bool due(double s, double planner_frequency) const {
    return replan || !valid || (planner_frequency > 0 && s >= planned_at + 1.0 / planner_frequency);
  }
};

// The global planner's map: the world's, fixed, or the sensed costmap, whose navigation
// function moves onto each new snapshot when its cells have changed since the last one
// (NavigationFunction::update keeps the search where the change is out of its reach).
class GlobalPlanSource {
 public:
  GlobalPlanSource(const World& world, const Pose2D& goal, double inscribed_radius,
                   const ClosedLoopConfig& config)
      : goal_(goal), planner_(globalPlannerFor(inscribed_radius)) {
    if (config.global_map == GlobalMap::Known) {
      map_ = std::make_unique<Costmap>(world.cells(), world.width(), world.height(),
                                       world.resolution(), world.origin());
      nav_ = std::make_unique<NavigationFunction>(*map_, Point2{goal.x, goal.y}, planner_);
      return;
    }
    CostmapConfig c = config.costmap;
    c.rolling_window = false;
    c.width = world.width() * world.resolution();
    c.height = world.height() * world.resolution();
    c.resolution = world.resolution();
    c.origin_x = world.origin().x;
    c.origin_y = world.origin().y;
    sensed_ = std::make_unique<RollingCostmap>(c);
  }

  void update(const LaserScan& scan, const Pose2D& pose) {
    if (sensed_) sensed_->update(scan, pose);
  }
  void clearOutside(const Pose2D& pose, double side) {
    if (sensed_) sensed_->clearOutside(pose, side);
  }

  // Throws appld::Error when no path exists.
  std::vector<Point2> pathFrom(const Point2& from) {
    if (sensed_ && (!nav_ || sensed_->lethal() != planned_lethal_)) {
      planned_lethal_ = sensed_->lethal();
      // The new map is in place before the navigation function moves onto it, so that
      // a throw leaves nothing pointing at a freed map.
      auto previous = std::exchange(map_, std::make_unique<Costmap>(sensed_->snapshot()));
      if (nav_) {
        nav_->update(*map_);
      } else {
        nav_ = std::make_unique<NavigationFunction>(*map_, Point2{goal_.x, goal_.y}, planner_);
      }
    }
    return nav_->pathFrom(from);
  }

 private:
  Pose2D goal_;
  GlobalPlannerConfig planner_;
  std::unique_ptr<RollingCostmap> sensed_;
  std::vector<std::uint8_t> planned_lethal_;  // the sensed cells map_ was made of
  std::unique_ptr<Costmap> map_;
  std::unique_ptr<NavigationFunction> nav_;
};

// A failed attempt leaves the kept plan (if any) in force, as move_base keeps the
// controller's plan until a new one arrives.
bool tracePlan(KeptPlan& plan, GlobalPlanSource& nav, const Point2& from, double t) {
  plan.planned_at = t;
  plan.replan = false;
  try {
    plan.points = nav.pathFrom(from);
    plan.valid = true;
    return true;
  } catch (const Error&) {
    return false;
  }
}

// rotate_recovery reads TrajectoryPlannerROS's turning limits: a DWA's own.
RotateRecoveryConfig rotateConfigFor(const LocalPlanner& planner, RotateRecoveryConfig c) {
  if (const auto* dwa = dynamic_cast<const dwa::DwaPlanner*>(&planner)) {
    c.acc_lim_th = dwa->config().acc_lim_theta;
    c.max_rotational_vel = dwa->dwaParams().max_vel_theta;
    c.min_rotational_vel = dwa->config().min_in_place_vel_theta;
    c.tolerance = dwa->config().yaw_goal_tolerance;
  }
  return c;
}

int internReason(ClosedLoopResult& out, const std::string& reason) {
  for (std::size_t i = 0; i < out.reasons.size(); ++i)
    if (out.reasons[i] == reason) return static_cast<int>(i);
  out.reasons.push_back(reason);
  return static_cast<int>(out.reasons.size()) - 1;
}

}  // namespace

ClosedLoopResult runClosedLoop(Simulator& sim, LocalPlanner& planner, const Pose2D& start,
                               const Pose2D& goal, const ClosedLoopConfig& config,
                               const ParameterPolicy& policy) {
  if (!(config.odom_rate > 0) || !(config.scan_rate > 0) || !(config.controller_frequency > 0)) {
    throw Error("closed loop: rates must be positive");
  }
  if (!(config.time_limit > 0) || !(config.epsilon > 0))
    throw Error("closed loop: time_limit and epsilon must be positive");
  const int ticks_per_scan =
      std::max(1, static_cast<int>(std::lround(config.odom_rate / config.scan_rate)));
  const double dt = 1.0 / config.odom_rate;
  GlobalPlanSource nav(sim.world(), goal, planner.footprint().inscribedRadius(), config);

  ClosedLoopResult out;
  sim.reset(start);
  planner.reset();
  RollingCostmap rolling(config.costmap);
  ControllerSchedule schedule(kControllerPhase, config.controller_frequency, config.compute,
                              config.seed ^ kJitterSeedSalt);
  std::unique_ptr<Costmap> frame;  // the newest scan's local costmap
  KeptPlan plan;
  // Grids for the current costmap and plan, searched only as far as the planner reads
  // them; rebuilt whenever either changes.
  std::unique_ptr<MapGridCache> map_grids;
  MoveBase move_base(config.move_base);
  move_base.start(0.0, start);
  const RotateRecoveryConfig rotate_config = rotateConfigFor(planner, config.move_base.rotate);
  std::unique_ptr<RotateRecovery> rotation;  // while a rotate recovery is turning
  LaserScan latest_scan;
  Pose2D odom_pose = start;
  Velocity odom_vel{};

  struct Output {
    double publish;
    Velocity cmd;
  };
  std::deque<Output> pending;
  bool active = false;
  Output current{0.0, {}};
  std::deque<std::pair<double, Point2>> history;

  long tick = 0;
  double t = 0.0;
  auto finish = [&](Outcome o, std::string reason) {
    out.outcome = o;
    out.time = t;
    out.reason = std::move(reason);
  };
  const double inf = std::numeric_limits<double>::infinity();
  while (true) {
    // Events due now, in the order that makes "newest output in (t - eps, t]" and
    // "newest sensor frame at or before s" hold exactly.
    while (!pending.empty() && pending.front().publish <= t) {
      current = pending.front();
      active = true;
      pending.pop_front();
    }
    if (active && current.publish + config.epsilon <= t) active = false;
    const double tick_time = static_cast<double>(tick) * dt;
    if (tick_time <= t) {
      const Pose2D p = sim.pose();
      odom_pose = p;
      odom_vel = sim.velocity();
      out.odom_times.push_back(tick_time);
      out.poses.insert(out.poses.end(), {p.x, p.y, p.theta});
      out.velocities.insert(out.velocities.end(), {odom_vel.v, odom_vel.omega});
      const Velocity wheels = active ? current.cmd : Velocity{};
      out.cmd_times.push_back(tick_time);
      out.commands.insert(out.commands.end(), {wheels.v, wheels.omega});
      if (tick % ticks_per_scan == 0) {
        latest_scan = sim.scan(config.seed * kScanSeedStride + static_cast<std::uint64_t>(tick));
        out.scan_times.push_back(tick_time);
        out.ranges.insert(out.ranges.end(), latest_scan.ranges.begin(), latest_scan.ranges.end());
        out.beams = static_cast<int>(latest_scan.ranges.size());
        out.scan_geometry = {latest_scan.angle_min,
                             latest_scan.angle_increment,
                             latest_scan.range_min,
                             latest_scan.range_max,
                             {}};
        rolling.update(latest_scan, p);
        nav.update(latest_scan, p);
        frame = std::make_unique<Costmap>(rolling.snapshot());
        map_grids.reset();
        if (config.replan_every_scan) plan.valid = tracePlan(plan, nav, {p.x, p.y}, tick_time);
      }
      history.push_back({tick_time, {p.x, p.y}});
      while (!history.empty() && history.front().first < tick_time - config.stuck_window)
        history.pop_front();
      ++tick;
      if (sim.collided())
        return finish(Outcome::Collision, "the footprint touched an obstacle"), out;
      if (std::hypot(p.x - goal.x, p.y - goal.y) <= config.goal_tolerance)
        return finish(Outcome::Success, "within goal_tolerance of the goal"), out;
      if (config.stuck_window > 0 && tick_time >= config.stuck_window && !history.empty() &&
          std::hypot(p.x - history.front().second.x, p.y - history.front().second.y) <
              config.stuck_distance) {
        return finish(Outcome::Stuck, "moved less than stuck_distance within stuck_window"), out;
      }
      if (tick_time >= config.time_limit)
        return finish(Outcome::Timeout, "time_limit reached"), out;
    }
    if (schedule.cycleStart() <= t && frame) {
      const double s = schedule.cycleStart();
      int context = -1;
      PlanResult r;
      std::string why;
      move_base.observe(s, odom_pose);
      if (!rotation && move_base.state() == MoveBaseState::Clearing) {
        RecoveryBehavior b;
        if (!move_base.nextRecovery(b)) return finish(Outcome::Aborted, move_base.reason()), out;
        out.recoveries.push_back({s, b, move_base.trigger()});
        if (b == RecoveryBehavior::RotateRecovery) {
          rotation = std::make_unique<RotateRecovery>(rotate_config, odom_pose.theta);
        } else {
          if (config.move_base.reset_clears_obstacle_layer) {
            rolling.clearOutside(odom_pose, move_base.resetDistance(b));
            nav.clearOutside(odom_pose, move_base.resetDistance(b));
          }
          move_base.recovered(s);
          why = recoveryName(b);
        }
      }
      if (rotation) {
        const RotateRecovery::Step step =
            rotation->step(odom_pose, *frame, planner.footprint(), r.cmd);
        why = step == RotateRecovery::Step::Blocked ? "rotate_recovery: blocked, gave up"
                                                    : "rotate_recovery";
        if (step != RotateRecovery::Step::Turning) {
          rotation.reset();
          move_base.recovered(s);
        }
      } else if (why.empty()) {
        if (policy) context = policy({s, &latest_scan, odom_pose}, planner);
        if (!config.replan_every_scan && (move_base.state() == MoveBaseState::Planning ||
                                          plan.due(s, config.planner_frequency))) {
          const bool found = tracePlan(plan, nav, {odom_pose.x, odom_pose.y}, s);
          move_base.planned(s, found);
          if (found) map_grids.reset();
        } else if (config.replan_every_scan) {
          move_base.planned(s, plan.valid);
        }
        if (!config.replan_every_scan && plan.valid && prunePlan(odom_pose, plan.points))
          map_grids.reset();
        if (move_base.state() == MoveBaseState::Controlling) {
          if (!map_grids) map_grids = std::make_unique<MapGridCache>(true);
          PlanningFrame view;
          view.costmap = frame.get();
          view.map_grids = map_grids.get();
          view.path = &plan.points;
          view.goal = goal;
          r = planner.plan(view, odom_pose, odom_vel);
          move_base.controlled(s, r.valid);
          if (!r.valid) {
            r.cmd = {};  // move_base publishes zero and goes back to planning
            plan.replan = true;
          }
          why = r.reason;
        } else {
          why = "move_base: no global plan";
        }
      }
      const double published = schedule.finishCycle(r.work);
      // A command computed from a state older than its own lifetime is stale on
      // arrival; the base discards it (the same rule as replay's matching).
      if (published - s < config.epsilon) pending.push_back({published, r.cmd});
      out.cycle_start.push_back(s);
      out.publish.push_back(published);
      out.out_v.push_back(r.cmd.v);
      out.out_omega.push_back(r.cmd.omega);
      out.cycle_context.push_back(context);
      out.cycle_reason.push_back(internReason(out, why));
      continue;  // a zero-latency output may be due now
    }
    double next = static_cast<double>(tick) * dt;
    if (!pending.empty()) next = std::min(next, pending.front().publish);
    if (active) next = std::min(next, current.publish + config.epsilon);
    next = std::min(next, frame ? schedule.cycleStart() : inf);
    if (next > t) {
      sim.step(active ? current.cmd : Velocity{}, next - t);
      t = next;
    }
  }
}

}  // namespace appld
