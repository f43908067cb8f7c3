#include "appld/robot_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "appld/deploy/adaptive_planner.hpp"
#include "appld/deploy/model_file.hpp"
#include "appld/dwa/dwa_planner.hpp"
#include "appld/local_planner.hpp"
#include "appld/simulator.hpp"
#include "deploy_fixtures.hpp"

namespace appld {
namespace {

const ParamSpec& find(const std::vector<ParamSpec>& spec, const std::string& name) {
  for (const ParamSpec& p : spec)
    if (p.name == name) return p;
  throw Error("no " + name);
}

TEST(RobotProfile, JackalSpaceIsThePlannerTable) {
  const RobotProfile jackal = RobotProfile::builtin("jackal");
  const std::vector<ParamSpec> mine = jackal.spec("dwa");
  const std::vector<ParamSpec>& table = plannerSpec("dwa");
  ASSERT_EQ(mine.size(), table.size());
  for (std::size_t i = 0; i < mine.size(); ++i) {
    EXPECT_EQ(mine[i].name, table[i].name);
    EXPECT_EQ(mine[i].default_value, table[i].default_value) << mine[i].name;
    EXPECT_EQ(mine[i].lower, table[i].lower) << mine[i].name;
    EXPECT_EQ(mine[i].upper, table[i].upper) << mine[i].name;
  }
}

TEST(RobotProfile, JackalPlansWithItsPaddedOutline) {
  const Footprint fp = RobotProfile::builtin("jackal").planningFootprint();
  // 0.21 x 0.165 half-extents padded by 0.1 m.
  EXPECT_NEAR(fp.inscribedRadius(), 0.265, 1e-12);
  EXPECT_NEAR(fp.circumscribedRadius(), std::hypot(0.31, 0.265), 1e-12);
  EXPECT_NEAR(RobotProfile::builtin("jackal").body().inscribedRadius(), 0.165, 1e-12);
}

TEST(RobotProfile, SpeedBoundsStopAtTheBaseLimits) {
  // The BWIBot's base: 1 m/s, 2 rad/s; e-band's table allows 2.0 and 3.14.
  const std::vector<ParamSpec> s = RobotProfile::builtin("bwibot").spec("eband");
  EXPECT_EQ(find(s, "max_vel_lin").upper, 1.0);
  EXPECT_EQ(find(s, "max_vel_th").upper, 2.0);
  EXPECT_EQ(find(s, "costmap_weight").upper, find(plannerSpec("eband"), "costmap_weight").upper);
}

TEST(RobotProfile, UnsetKeysTakeRosDefaults) {
  const RobotProfile p = RobotProfile::fromJson(R"({"robot_radius": 0.17})");
  EXPECT_EQ(p.name, "custom");
  EXPECT_EQ(p.footprint.size(), 16u);
  EXPECT_NEAR(p.body().circumscribedRadius(), 0.17, 1e-12);
  EXPECT_EQ(p.footprint_padding, 0.01);  // costmap_2d
  EXPECT_EQ(p.inflation_radius, 0.55);   // costmap_2d
  EXPECT_EQ(p.dwa.sim_time, 1.7);        // BaseLocalPlanner.cfg, not initialize()'s 1.0
  EXPECT_EQ(p.dwa.escape_reset_theta, M_PI / 2);
  EXPECT_EQ(p.dwa.min_vel_x, 0.0);
  EXPECT_FALSE(p.dwa.dwa_mode);
  EXPECT_TRUE(p.dwa.holonomic_robot);
  EXPECT_EQ(p.dwa.bias_scaling, dwa::DwaBiasScaling::kNone);
}

TEST(RobotProfile, DwaIsRefusedWhereRosWouldRunSomethingElse) {
  const RobotProfile p = RobotProfile::fromJson(R"({"robot_radius": 0.17})");
  try {
    p.spec("dwa");
    FAIL() << "a profile with dwa: false was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("TrajectoryPlannerROS.dwa"), std::string::npos);
  }
  EXPECT_NO_THROW(p.spec("eband"));  // e-band does not care about TrajectoryPlannerROS
}

// A small circular robot of radius 0.17 m, 0.26 m/s, as its owner's files describe it.
const char* kSmallRobot = R"({
  "name": "small",
  "robot_radius": 0.17,
  "footprint_padding": 0.02,
  "inflation_radius": 0.25,
  "TrajectoryPlannerROS": {
    "max_vel_x": 0.26, "min_vel_x": 0.05, "max_vel_theta": 1.8, "acc_lim_x": 2.0,
    "acc_lim_theta": 3.0, "vx_samples": 8, "path_distance_bias": 0.5, "pdist_scale": 0.9,
    "dwa": true, "holonomic_robot": false, "meter_scoring": true,
    "publish_cost_grid_pc": true, "max_rotational_vel": 2.5
  }
})";

TEST(RobotProfile, ReadsTheUsersPlannerValues) {
  const RobotProfile p = RobotProfile::fromJson(kSmallRobot);
  const std::vector<ParamSpec> s = p.spec("dwa");
  EXPECT_EQ(find(s, "max_vel_x").default_value, 0.26);
  EXPECT_EQ(find(s, "max_vel_x").upper, 0.26);  // the robot's own limit
  EXPECT_EQ(find(s, "max_vel_theta").upper, 1.8);
  EXPECT_EQ(find(s, "vx_samples").default_value, 8);
  EXPECT_EQ(find(s, "pdist_scale").default_value, 0.5);  // the current name wins
  EXPECT_EQ(find(s, "inflation_radius").default_value, 0.25);
  EXPECT_EQ(find(s, "occdist_scale").default_value, 0.01);  // unset: the cfg's
  EXPECT_EQ(p.dwa.min_vel_x, 0.05);
  EXPECT_EQ(p.limits.max_v, 0.26);
  EXPECT_EQ(p.limits.acc_v, 2.0);
  EXPECT_EQ(p.dwa.bias_scaling, dwa::DwaBiasScaling::kResolution);
  ASSERT_EQ(p.ignored.size(), 2u);
  EXPECT_EQ(p.ignored[0].rfind("TrajectoryPlannerROS.max_rotational_vel", 0), 0u);
  EXPECT_EQ(p.ignored[1], "TrajectoryPlannerROS.publish_cost_grid_pc");
}

TEST(RobotProfile, PlannerUsesTheRobotsFootprintAndSpace) {
  const RobotProfile p = RobotProfile::fromJson(kSmallRobot);
  const auto planner = makePlanner("dwa", p);
  EXPECT_EQ(planner->footprint().circumscribedRadius(),
            Footprint::circle(0.17).padded(0.02).circumscribedRadius());
  EXPECT_EQ(planner->footprint().polygon().size(), 16u);
  EXPECT_EQ(planner->params()[0], 0.26);
  std::vector<double> too_fast = planner->params();
  too_fast[0] = 0.5;
  EXPECT_THROW(planner->setParams(too_fast), Error);
  const auto& dwa = dynamic_cast<const dwa::DwaPlanner&>(*planner);
  EXPECT_EQ(dwa.config().min_vel_x, 0.05);
}

TEST(RobotProfile, UserBoundsWidenTheSpace) {
  RobotProfile p = RobotProfile::fromJson(kSmallRobot);
  p.bounds["max_vel_x"] = {0.1, 0.4};
  EXPECT_EQ(find(p.spec("dwa"), "max_vel_x").upper, 0.4);
}

TEST(RobotProfile, JsonRoundTripsEveryValue) {
  for (const RobotProfile& p : {RobotProfile::builtin("jackal"), RobotProfile::builtin("bwibot"),
                                RobotProfile::fromJson(kSmallRobot)}) {
    const std::string text = p.toJson();
    const RobotProfile q = RobotProfile::fromJson(text);
    EXPECT_EQ(q.toJson(), text) << p.name;
    EXPECT_EQ(q.spec("eband").size(), p.spec("eband").size());
    EXPECT_LE(find(q.spec("eband"), "max_vel_lin").default_value, q.limits.max_v);
  }
}

TEST(RobotProfile, BadInputNamesTheKey) {
  const auto message = [](const std::string& text) {
    try {
      RobotProfile::fromJson(text);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"robot_radius": -1})").find("robot_radius must be positive"),
            std::string::npos);
  EXPECT_NE(message(R"({"footprint": [[0, 0], [1, 0]]})").find("footprint"), std::string::npos);
  EXPECT_NE(
      message(R"({"robot_radius": 0.2, "footprint": [[1,1],[1,-1],[-1,0]]})").find("not both"),
      std::string::npos);
  EXPECT_NE(message(R"({"robt_radius": 0.2})").find("unknown key 'robt_radius'"),
            std::string::npos);
  EXPECT_NE(message(R"({"TrajectoryPlannerROS": {"sim_time": "long"}})")
                .find("TrajectoryPlannerROS.sim_time must be a number"),
            std::string::npos);
  EXPECT_NE(message(R"({"bounds": {"max_vel_x": [1, 0.5]}})").find("lower < upper"),
            std::string::npos);
  EXPECT_NE(message(R"({"bounds": {"speed": [0, 1]}})").find("no planner tunes"),
            std::string::npos);
  EXPECT_NE(message("{not json").find("not valid JSON"), std::string::npos);
  EXPECT_THROW(RobotProfile::builtin("roomba"), Error);
  EXPECT_EQ(RobotProfile::resolve("", "eband").name, "bwibot");
  EXPECT_EQ(RobotProfile::resolve("jackal", "eband").name, "jackal");
}

TEST(RobotProfile, DefaultOutsideUserBoundsIsAnError) {
  RobotProfile p = RobotProfile::fromJson(kSmallRobot);
  p.bounds["max_vel_x"] = {0.3, 0.4};
  EXPECT_THROW(p.spec("dwa"), Error);
}

TEST(RobotProfile, SimulatorTakesBodyLimitsAndLidar) {
  const RobotModel m = RobotModel::fromProfile(RobotProfile::builtin("bwibot"));
  EXPECT_EQ(m.lidar.beams, 682);
  EXPECT_EQ(m.limits.max_v, 1.0);
  EXPECT_NEAR(m.body.circumscribedRadius(), 0.3, 1e-12);
}

TEST(RobotProfile, ModelFileCarriesTheRobotIntoDeployment) {
  nlohmann::json m = deploy_test::smallModel();
  const Model plain = parseModel(m.dump());
  EXPECT_EQ(plain.robot.name, "jackal");  // a file from before profiles

  RobotProfile small = RobotProfile::fromJson(kSmallRobot);
  small.bounds["max_vel_x"] = {0.1, 0.6};  // the fixture's contexts drive at 0.3 and 0.5
  m["robot"] = nlohmann::json::parse(small.toJson());
  const Model tuned = parseModel(m.dump());
  EXPECT_EQ(tuned.robot.toJson(), small.toJson());
  AdaptivePlanner adaptive(tuned);
  EXPECT_EQ(adaptive.footprint().circumscribedRadius(),
            small.planningFootprint().circumscribedRadius());

  // A theta outside this robot's space is refused at load time.
  small.bounds.erase("max_vel_x");
  m["robot"] = nlohmann::json::parse(small.toJson());
  try {
    parseModel(m.dump(), "m.json");
    FAIL() << "a model faster than its robot was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_vel_x"), std::string::npos) << e.what();
  }
  m["robot"] = {{"robot_radius", "wide"}};
  EXPECT_THROW(parseModel(m.dump()), Error);
}

}  // namespace
}  // namespace appld
