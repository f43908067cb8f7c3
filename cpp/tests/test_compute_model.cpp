#include <gtest/gtest.h>

#include "appld/compute_model.hpp"
#include "appld/dwa/dwa_planner.hpp"
#include "scenes.hpp"

TEST(ComputeModel, JackalDefaultsFitThePeriodDenseSamplingDoesNot) {
  scenes::Frame f(scenes::costmap([](double, double) { return false; }), {0, 0}, {4.0, 0.0, 0.0});
  appld::dwa::DwaPlanner dwa;
  const appld::ComputeModel model;
  const auto def = dwa.plan(f.view(), {0, 0, 0}, {0.5, 0.0});
  const double c_def = model.seconds(def.work);
  EXPECT_GT(c_def, 0.008);
  EXPECT_LT(c_def, 0.020);
  appld::dwa::DwaParams dense;
  dense.vx_samples = 20;
  dense.vtheta_samples = 60;
  dense.max_vel_x = 2.0;
  dwa.setParams(dense.toVector());
  const auto d = dwa.plan(f.view(), {0, 0, 0}, {1.5, 0.0});
  EXPECT_GT(model.seconds(d.work), 0.1);  // well over the 50 ms period
}

TEST(ComputeModel, MonotoneInSamplingDensity) {
  scenes::Frame f(scenes::costmap([](double x, double y) { return std::hypot(x - 1.5, y) < 0.2; }),
                  {0, 0}, {4.0, 0.0, 0.0});
  appld::dwa::DwaPlanner dwa;
  const appld::ComputeModel model;
  double prev = 0.0;
  for (int vt = 3; vt <= 60; vt += 3) {
    appld::dwa::DwaParams p;
    p.vtheta_samples = vt;
    dwa.setParams(p.toVector());
    const double c = model.seconds(dwa.plan(f.view(), {0, 0, 0}, {0.3, 0.0}).work);
    EXPECT_GE(c, prev) << "vtheta_samples " << vt;
    prev = c;
  }
}

TEST(ControllerSchedule, PeriodOrComputeWhicheverIsLonger) {
  appld::ComputeModel model;
  model.base = 0.01;
  appld::ControllerSchedule s(1.0, 20.0, model, 0);
  EXPECT_DOUBLE_EQ(s.cycleStart(), 1.0);
  EXPECT_DOUBLE_EQ(s.finishCycle({}), 1.01);  // publish after 10 ms
  EXPECT_DOUBLE_EQ(s.cycleStart(), 1.05);     // next cycle one period later
  appld::PlannerWork heavy;
  heavy.steps = 200000;  // 0.01 + 0.1 s
  EXPECT_NEAR(s.finishCycle(heavy), 1.05 + 0.11, 1e-12);
  EXPECT_NEAR(s.cycleStart(), 1.16, 1e-12);  // late: starts when the last one published
}

TEST(ControllerSchedule, SeededJitter) {
  appld::ComputeModel model;
  model.jitter = 0.2;
  auto run = [&](std::uint64_t seed) {
    appld::ControllerSchedule s(0.0, 20.0, model, seed);
    std::vector<double> out;
    for (int i = 0; i < 20; ++i) out.push_back(s.finishCycle({}) - s.cycleStart());
    return out;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}
