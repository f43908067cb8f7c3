// Robot code against the installed library.
//
//   appld_consumer              plans one DWA cycle: a wall ahead-left of the robot, the
//                               goal straight ahead; prints the command and its work.
//   appld_consumer model.json   a small robot loop with the tuned model: every cycle a
//                               simulated scan (castScan on the same little world) and
//                               odometry go into the AdaptivePlanner, which recognises the
//                               context, switches theta and plans; prints context and
//                               command per cycle.
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "appld/cycle.hpp"
#include "appld/deploy/adaptive_planner.hpp"
#include "appld/ray_caster.hpp"

namespace {

appld::World littleWorld() {
  const int w = 200, h = 200;
  std::vector<std::uint8_t> cells(w * h, 0);
  for (int y = 110; y < 130; ++y) cells[y * w + 120] = 1;  // a short wall
  return appld::World(cells, w, h, 0.05, {0.0, 0.0});
}

int oneCycle() {
  const appld::World world = littleWorld();
  const appld::Pose2D pose{5.0, 5.0, 0.0};
  appld::LidarConfig lidar;
  lidar.noise_std = 0.0;
  const appld::LaserScan scan = appld::castScan(world, pose, lidar, 1);

  auto planner = appld::makePlanner("dwa");
  const appld::PlanResult r =
      appld::planFromScan(*planner, scan, pose, {0.0, 0.0}, {9.0, 5.0, 0.0});
  std::printf("cmd v=%.3f omega=%.3f valid=%d rollouts=%lld steps=%lld\n", r.cmd.v, r.cmd.omega,
              r.valid ? 1 : 0, static_cast<long long>(r.work.rollouts),
              static_cast<long long>(r.work.steps));
  return r.valid ? 0 : 1;
}

int robotLoop(const char* model_path) {
  appld::AdaptivePlanner planner(appld::loadModel(model_path));
  const appld::Model& model = planner.model();
  std::printf("model %s: planner %s, %zu contexts, window %d, %d beams\n", model_path,
              model.planner.c_str(), model.contexts.size(), model.window, model.scan.beams);

  // The LiDAR the model was trained with (its beam count and field of view).
  appld::LidarConfig lidar;
  lidar.beams = model.scan.beams;
  lidar.fov = model.scan.angle_increment * (model.scan.beams - 1);
  lidar.range_min = model.scan.range_min;
  lidar.range_max = model.scan.range_max;
  const appld::World world = littleWorld();
  const appld::Pose2D goal{9.0, 5.0, 0.0};
  appld::Pose2D pose{2.0, 5.0, 0.0};
  appld::Velocity velocity{};
  const double dt = 0.1;  // one cycle per scan at 10 Hz
  for (int k = 0; k < 40; ++k) {
    const appld::LaserScan scan =
        appld::castScan(world, pose, lidar, static_cast<std::uint64_t>(k));
    const appld::PlanResult r = planner.planScan(scan, pose, velocity, goal);
    std::printf("cycle %2d x=%.2f y=%.2f context=%d (raw %d) cmd v=%.3f omega=%.3f\n", k, pose.x,
                pose.y, planner.context(), planner.rawContext(), r.cmd.v, r.cmd.omega);
    if (r.goal_reached || std::hypot(goal.x - pose.x, goal.y - pose.y) < 0.3) break;
    // Odometry of an ideal differential drive following the command for one cycle.
    velocity = r.cmd;
    pose.theta = appld::normalizeAngle(pose.theta + velocity.omega * dt);
    pose.x += velocity.v * std::cos(pose.theta) * dt;
    pose.y += velocity.v * std::sin(pose.theta) * dt;
  }
  std::printf("context switches: %ld\n", planner.switches());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return oneCycle();
  try {
    return robotLoop(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
