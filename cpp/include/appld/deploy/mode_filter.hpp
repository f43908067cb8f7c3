// B_phi (the paper's eq. 3): the context reported at time t is the mode of the last p
// raw predictions, so a single misclassified scan does not swap the planner's
// parameters. The tie rule is the one Python's ModeFilter documents, so both sides
// switch on the same frames (appld_mode_filter runs this filter for Python): among the
// contexts tied for the highest count keep the active one (the previous output) if it
// is tied, else take the tied one seen most recently in the window. Until p
// predictions have arrived the mode is over those seen.
#pragma once

#include <vector>

#include "appld/types.hpp"

namespace appld {

class APPLD_API ModeFilter {
 public:
  // Throws appld::Error when window < 1.
  explicit ModeFilter(int window);

  // Appends one prediction (a context index >= 0) and returns the filtered context.
  int update(int prediction);
  // The filtered context, -1 before the first update.
  int active() const { return active_; }
  int window() const { return window_; }
  void reset();

 private:
  int window_;
  std::vector<int> ring_;  // the last `size_` predictions, oldest at head_
  int head_ = 0;
  int size_ = 0;
  std::vector<int> counts_;  // per context index, over the window
  int active_ = -1;
};

}  // namespace appld
