// nav2_controller's SimpleGoalChecker (Nav2's general_goal_checker), which the
// controller server asks before each cycle: the goal is reached when the plan segment is
// no longer than path_length_tolerance, the robot is within xy_goal_tolerance of the
// goal (stateful: once inside, the position is not checked again until reset) and its
// heading within yaw_goal_tolerance of the goal's.
#pragma once

#include <vector>

#include "appld/types.hpp"

namespace appld::dwb {

class APPLD_API SimpleGoalChecker {
 public:
  SimpleGoalChecker(double xy_tolerance, double yaw_tolerance, double path_length_tolerance,
                    bool stateful)
      : xy_(xy_tolerance),
        yaw_(yaw_tolerance),
        path_length_(path_length_tolerance),
        stateful_(stateful) {}
  bool reached(const Pose2D& pose, const Pose2D& goal, const std::vector<Point2>& segment);
  void reset() { check_xy_ = true; }

 private:
  double xy_, yaw_, path_length_;
  bool stateful_;
  bool check_xy_ = true;
};

// FeasiblePathHandler::findPlanSegment on a path given from the robot on: from the point
// nearest the robot (the last of equals, searched within the first `search_distance` of
// path length; never the path's last point when there are two or more) up to, not
// including, the first point more than prune_distance of path length beyond it.
APPLD_API std::vector<Point2> planSegment(const std::vector<Point2>& path, const Pose2D& pose,
                                          double search_distance, double prune_distance);

}  // namespace appld::dwb
