// The whole DWB planner on small scenes: the parameter table, the path segment, the goal
// checker, and plan() toward a goal ahead, facing a wall, boxed in, and at the goal.
#include <gtest/gtest.h>

#include <cmath>

#include "appld/dwb/dwb_planner.hpp"
#include "appld/dwb/velocity_iterator.hpp"
#include "scenes.hpp"

using namespace appld;
using namespace appld::dwb;

namespace {

// A frame whose path runs from (0, 0) to `goal` in steps of 0.05 m, as a global planner
// at the costmap's resolution gives it (the path handler's segment ends 2 m along it).
scenes::Frame denseFrame(const std::function<bool(double, double)>& lethal, Pose2D goal) {
  scenes::Frame f(scenes::costmap(lethal), {0.0, 0.0}, goal);
  const double length = std::hypot(goal.x, goal.y);
  const int n = static_cast<int>(std::ceil(length / 0.05));
  f.path.clear();
  for (int i = 0; i <= n; ++i) f.path.push_back({goal.x * i / n, goal.y * i / n});
  return f;
}

bool open(double, double) { return false; }

}  // namespace

TEST(DwbPlanner, ParameterTableHasNav2NamesAndDefaults) {
  const auto& spec = dwbParamSpec();
  ASSERT_EQ(spec.size(), 11u);
  const char* names[] = {"max_vel_x",       "max_vel_theta",   "vx_samples",
                         "vtheta_samples",  "sim_time",        "BaseObstacle.scale",
                         "PathAlign.scale", "PathDist.scale",  "GoalAlign.scale",
                         "GoalDist.scale",  "inflation_radius"};
  const double defaults[] = {0.26, 1.0, 20, 20, 1.7, 0.02, 32.0, 32.0, 24.0, 24.0, 0.70};
  for (std::size_t i = 0; i < spec.size(); ++i) {
    EXPECT_EQ(spec[i].name, names[i]);
    EXPECT_EQ(spec[i].default_value, defaults[i]);
  }
  EXPECT_TRUE(spec[2].integer && spec[3].integer);
  EXPECT_EQ(plannerSpec("dwb").size(), 11u);
  EXPECT_EQ(makePlanner("dwb")->kind(), "dwb");
  EXPECT_EQ(plannerPreset("dwb", "default"), DwbParams().toVector());
  DwbPlanner p;
  // nav2_params.yaml's critics list, in its order (it decides what short-circuiting skips).
  std::vector<std::string> critics;
  for (const auto& c : p.critics()) critics.push_back(c->name());
  EXPECT_EQ(critics, (std::vector<std::string>{"RotateToGoal", "Oscillation", "BaseObstacle",
                                               "GoalAlign", "PathAlign", "PathDist", "GoalDist"}));
  std::vector<double> bad = DwbParams().toVector();
  bad[5] = 0.0;  // BaseObstacle.scale 0 would switch collision checking off
  EXPECT_THROW(p.setParams(bad), Error);
  EXPECT_EQ(p.params(), DwbParams().toVector());
}

TEST(DwbPlanner, PlanSegmentFromNearestPointToPruneDistance) {
  std::vector<Point2> path;
  for (int i = 0; i <= 40; ++i) path.push_back({0.1 * i, 0.0});
  // Nearest to x = 0.52: the point at 0.5; then up to 2.0 m of path beyond it (the point
  // at 2.5 is 2.0 m on, not past it; 2.6 is).
  const auto seg = planSegment(path, {0.52, 0.3, 0.0}, 10.0, 2.0);
  ASSERT_FALSE(seg.empty());
  EXPECT_NEAR(seg.front().x, 0.5, 1e-12);
  EXPECT_NEAR(seg.back().x, 2.5, 1e-9);
  // Never the last point alone.
  const auto end = planSegment(path, {9.0, 0.0, 0.0}, 10.0, 2.0);
  ASSERT_EQ(end.size(), 2u);
  EXPECT_NEAR(end.front().x, 3.9, 1e-12);
  // The search stops after search_distance of path: a later, nearer point is not found.
  const auto near = planSegment(path, {3.0, 0.0, 0.0}, 1.0, 2.0);
  EXPECT_NEAR(near.front().x, 1.0, 1e-9);
}

TEST(DwbPlanner, GoalCheckerIsStatefulInPosition) {
  SimpleGoalChecker g(0.25, 0.25, 1.0, true);
  const std::vector<Point2> seg = {{0.0, 0.0}, {0.1, 0.0}};
  const Pose2D goal{0.1, 0.0, 1.0};
  EXPECT_FALSE(g.reached({0.0, 0.0, 0.0}, goal, seg));  // inside, but the heading is off
  // Once inside, the position is no longer checked.
  EXPECT_TRUE(g.reached({0.5, 0.0, 0.9}, goal, seg));
  g.reset();
  EXPECT_FALSE(g.reached({0.5, 0.0, 0.9}, goal, seg));
  // A segment longer than 1 m: not reached wherever the robot is.
  EXPECT_FALSE(g.reached({0.1, 0.0, 1.0}, goal, {{0.0, 0.0}, {1.2, 0.0}}));
}

TEST(DwbPlanner, DrivesTowardAGoalStraightAhead) {
  const scenes::Frame f = denseFrame(open, {3.0, 0.0, 0.0});
  DwbPlanner p;
  const PlanResult r = p.plan(f.view(), {0.0, 0.0, 0.0}, {0.2, 0.0});
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_FALSE(r.goal_reached);
  // Straight on, the grids favour the farthest end cell. 0.26 m/s ends at x = 0.442 (cell
  // 108 of the map from -5 m), but so does 18/19 of it (x = 0.4187), and of equal totals
  // DWB keeps the first in sample order; 17/19 ends in cell 107.
  EXPECT_NEAR(r.cmd.v, 0.26 * 18 / 19, 1e-12);
  EXPECT_EQ(r.cmd.omega, 0.0);
  // 419 twists, each rolled out; BaseObstacle looks at each pose of each legal one.
  EXPECT_EQ(r.work.rollouts, 419);
  EXPECT_GT(r.work.steps, 419 * 9);
  EXPECT_GT(r.work.footprint_checks, 0);
}

TEST(DwbPlanner, RefusesToDriveIntoAWall) {
  // A wall 0.8 m ahead across the path to a goal behind it.
  const scenes::Frame f =
      denseFrame([](double x, double) { return x >= 0.8 && x < 1.0; }, {3.0, 0.0, 0.0});
  DwbPlanner p;
  const PlanResult r = p.plan(f.view(), {0.0, 0.0, 0.0}, {0.0, 0.0});
  ASSERT_TRUE(r.valid) << r.reason;
  // The chosen twist's own rollout stays out of the inscribed band in front of the wall.
  Trajectory t;
  TrajectoryGenerator(p.config())
      .generate({0.0, 0.0, 0.0}, {0.0, 0.0}, r.cmd,
                KinematicParameters::from(p.dwbParams(), p.config()), p.dwbParams().sim_time, t);
  EXPECT_LT(t.poses.back().x, 0.8 - p.footprint().inscribedRadius());
  // Full speed ahead would end 0.442 m on, in the inscribed band: not chosen.
  EXPECT_LT(r.cmd.v, 0.26 - 1e-9);
}

TEST(DwbPlanner, NoLegalTrajectoryGivesZeroAndAReason) {
  // Lethal cells right beside the robot: its centre already stands in the inscribed band,
  // and BaseObstacle checks the start pose of every trajectory.
  const scenes::Frame f =
      denseFrame([](double x, double) { return x >= 0.1 && x < 0.3; }, {3.0, 0.0, 0.0});
  DwbPlanner p;
  const PlanResult r = p.plan(f.view(), {0.0, 0.0, 0.0}, {0.0, 0.0});
  EXPECT_FALSE(r.valid);
  EXPECT_STREQ(r.reason, "no legal trajectory");
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_EQ(r.cmd.omega, 0.0);
  EXPECT_EQ(r.work.rollouts, 419);
}

TEST(DwbPlanner, StopsAtTheGoalAndRotatesToItsHeadingNearIt) {
  const scenes::Frame f = denseFrame(open, {0.1, 0.0, 0.0});
  DwbPlanner p;
  PlanResult r = p.plan(f.view(), {0.0, 0.0, 0.1}, {0.0, 0.0});
  EXPECT_TRUE(r.goal_reached);
  EXPECT_EQ(r.cmd.v, 0.0);
  // Facing away from the goal heading, standing: RotateToGoal allows rotations only.
  const scenes::Frame g = denseFrame(open, {0.1, 0.0, M_PI / 2});
  p.reset();
  r = p.plan(g.view(), {0.0, 0.0, 0.0}, {0.0, 0.0});
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_FALSE(r.goal_reached);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_GT(r.cmd.omega, 0.0);
}

// Short-circuiting skips the critics after the total passes the best; BaseObstacle comes
// after RotateToGoal and Oscillation, which score 0 away from the goal, so its lookups
// (the work the compute model prices) are never saved.
TEST(DwbPlanner, ShortCircuitKeepsTheCommand) {
  const scenes::Frame f = denseFrame(
      [](double x, double y) { return std::hypot(x - 1.0, y - 0.3) < 0.2; }, {3.0, 0.0, 0.0});
  DwbFixedConfig full;
  full.short_circuit_trajectory_evaluation = false;
  DwbPlanner a, b(full);
  const PlanResult ra = a.plan(f.view(), {0.0, 0.0, 0.0}, {0.1, 0.0});
  const PlanResult rb = b.plan(f.view(), {0.0, 0.0, 0.0}, {0.1, 0.0});
  ASSERT_TRUE(ra.valid && rb.valid);
  EXPECT_EQ(ra.cmd.v, rb.cmd.v);
  EXPECT_EQ(ra.cmd.omega, rb.cmd.omega);
  EXPECT_EQ(ra.work.footprint_checks, rb.work.footprint_checks);
}

TEST(DwbPlanner, BadFramesAreReported) {
  DwbPlanner p;
  PlanningFrame empty;
  EXPECT_STREQ(p.plan(empty, {}, {}).reason, "no costmap");
  const scenes::Frame f = denseFrame(open, {3.0, 0.0, 0.0});
  EXPECT_STREQ(p.plan(f.view(), {NAN, 0.0, 0.0}, {}).reason, "pose or velocity is not finite");
  PlanningFrame no_path = f.view();
  no_path.path = nullptr;
  EXPECT_STREQ(p.plan(no_path, {}, {}).reason, "no global path");
}
