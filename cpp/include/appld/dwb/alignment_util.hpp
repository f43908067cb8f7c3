// dwb_critics' getForwardPose: the point `distance` ahead of a pose along its heading,
// where the align critics read their grids.
#pragma once

#include <cmath>

#include "appld/types.hpp"

namespace appld::dwb {

inline Pose2D forwardPose(const Pose2D& pose, double distance) {
  return {pose.x + distance * std::cos(pose.theta), pose.y + distance * std::sin(pose.theta),
          pose.theta};
}

}  // namespace appld::dwb
