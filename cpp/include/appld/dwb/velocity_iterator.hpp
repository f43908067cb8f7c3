// dwb_plugins' XYThetaIterator over two OneDVelocityIterators (x outer, theta inner; a
// differential drive has the single y value 0). Each one-d window is what one step of
// `dt` reaches from the current velocity (clamped into [min, max] first) toward either
// limit; its samples run from the window's low end in equal increments and insert an
// exact 0 where they cross zero, so 20 theta samples over [-1, 1] give 21 values. Twists
// KinematicParameters::isValidSpeed rejects are skipped. The standard generator passes
// sim_time as `dt` (see DwbGenerator).
#pragma once

#include <vector>

#include "appld/dwb/kinematic_parameters.hpp"
#include "appld/types.hpp"

namespace appld::dwb {

class APPLD_API OneDVelocityIterator {
 public:
  OneDVelocityIterator(double current, double min, double max, double acc, double decel, double dt,
                       int samples);
  double velocity() const { return return_zero_now_ ? 0.0 : current_; }
  void next();
  void reset();
  bool finished() const;

 private:
  double min_vel_, max_vel_, increment_, current_ = 0.0;
  bool return_zero_ = true, return_zero_now_ = false;
};

// Every twist the iterator yields for one cycle, in DWB's order.
APPLD_API void sampleTwists(const Velocity& current, const KinematicParameters& kin, double dt,
                            int vx_samples, int vtheta_samples, std::vector<Velocity>& out);

}  // namespace appld::dwb
