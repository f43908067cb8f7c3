#include "appld/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "appld/distance_field.hpp"
#include "appld/ray_caster.hpp"

namespace appld {

RobotModel RobotModel::fromProfile(const RobotProfile& profile) {
  return {profile.name, profile.body(), profile.limits, profile.lidar};
}

RobotModel RobotModel::byName(const std::string& name) {
  return fromProfile(RobotProfile::builtin(name));
}

Simulator::Simulator(World world, RobotModel robot)
    : world_(std::move(world)), robot_(std::move(robot)) {
  distance_ = distanceField(world_.cells(), world_.width(), world_.height(), world_.resolution());
}

void Simulator::reset(const Pose2D& pose, const Velocity& velocity) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    throw Error("simulator: start pose is not finite");
  }
  pose_ = pose;
  velocity_ = velocity;
  time_ = 0.0;
  collided_ = collides(pose);
}

bool Simulator::collides(const Pose2D& pose) const {
  int cx, cy;
  world_.worldToCell(pose.x, pose.y, cx, cy);
  if (world_.occupiedCell(cx, cy)) return true;
  const double res = world_.resolution();
  const double clearance = distance_[static_cast<std::size_t>(cy) * world_.width() + cx];
  if (clearance > robot_.body.circumscribedRadius() + 2.0 * res) return false;
  // Sample the outline at a quarter cell; obstacles cannot hide inside a footprint
  // that moves less than a cell per sub-step.
  const std::vector<Point2> v = robot_.body.at(pose);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2& a = v[i];
    const Point2& b = v[(i + 1) % v.size()];
    const int n =
        std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / (0.25 * res))));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (world_.occupiedAt(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y))) return true;
    }
  }
  return false;
}

void Simulator::step(const Velocity& command, double dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt)) throw Error("simulator: dt must be a finite number >= 0");
  if (!std::isfinite(command.v) || !std::isfinite(command.omega))
    throw Error("simulator: command is not finite");
  const RobotLimits& L = robot_.limits;
  const Velocity target{std::clamp(command.v, -L.max_v, L.max_v),
                        std::clamp(command.omega, -L.max_omega, L.max_omega)};
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.005)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    time_ += h;
    if (collided_) {
      velocity_ = {};
      continue;
    }
    velocity_.v += std::clamp(target.v - velocity_.v, -L.acc_v * h, L.acc_v * h);
    velocity_.omega +=
        std::clamp(target.omega - velocity_.omega, -L.acc_omega * h, L.acc_omega * h);
    Pose2D next = pose_;
    // Exact arc integration of a constant (v, omega) over the sub-step.
    if (std::fabs(velocity_.omega) > 1e-9) {
      const double r = velocity_.v / velocity_.omega;
      next.x += r * (std::sin(pose_.theta + velocity_.omega * h) - std::sin(pose_.theta));
      next.y -= r * (std::cos(pose_.theta + velocity_.omega * h) - std::cos(pose_.theta));
    } else {
      next.x += velocity_.v * std::cos(pose_.theta) * h;
      next.y += velocity_.v * std::sin(pose_.theta) * h;
    }
    next.theta = normalizeAngle(pose_.theta + velocity_.omega * h);
    if (collides(next)) {
      collided_ = true;
      velocity_ = {};
      continue;
    }
    pose_ = next;
  }
}

LaserScan Simulator::scan(std::uint64_t seed) const {
  return castScan(world_, pose_, robot_.lidar, seed);
}

}  // namespace appld
