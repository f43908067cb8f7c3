// Plans one DWA cycle with the installed library: a wall ahead-left of the robot, the
// goal straight ahead; prints the command and the work the cycle did.
#include <cstdio>
#include <vector>

#include "appld/cycle.hpp"
#include "appld/ray_caster.hpp"

int main() {
  const int w = 200, h = 200;
  std::vector<std::uint8_t> cells(w * h, 0);
  for (int y = 110; y < 130; ++y) cells[y * w + 120] = 1;  // a short wall
  const appld::World world(cells, w, h, 0.05, {0.0, 0.0});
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
