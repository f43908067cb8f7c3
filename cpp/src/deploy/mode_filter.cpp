#include "appld/deploy/mode_filter.hpp"

#include <algorithm>
#include <string>

namespace appld {

ModeFilter::ModeFilter(int window) : window_(window) {
  if (window < 1)
    throw Error("mode filter: window must be at least 1, got " + std::to_string(window));
  ring_.assign(static_cast<std::size_t>(window), 0);
}

void ModeFilter::reset() {
  head_ = 0;
  size_ = 0;
  std::fill(counts_.begin(), counts_.end(), 0);
  active_ = -1;
}

int ModeFilter::update(int prediction) {
  if (prediction < 0)
    throw Error("mode filter: a prediction must be a context index >= 0, got " +
                std::to_string(prediction));
  if (static_cast<std::size_t>(prediction) >= counts_.size()) {
    counts_.resize(static_cast<std::size_t>(prediction) + 1, 0);
  }
  if (size_ == window_) {
    --counts_[static_cast<std::size_t>(ring_[static_cast<std::size_t>(head_)])];
    ring_[static_cast<std::size_t>(head_)] = prediction;
    head_ = (head_ + 1) % window_;
  } else {
    ring_[static_cast<std::size_t>((head_ + size_) % window_)] = prediction;
    ++size_;
  }
  ++counts_[static_cast<std::size_t>(prediction)];
  const int best = *std::max_element(counts_.begin(), counts_.end());
  if (active_ >= 0 && counts_[static_cast<std::size_t>(active_)] == best) return active_;
  // The active context is not (or no longer) among the top: the tied context seen most
  // recently wins, which is the unique top when there is no tie.
  for (int i = size_ - 1; i >= 0; --i) {
    const int c = ring_[static_cast<std::size_t>((head_ + i) % window_)];
    if (counts_[static_cast<std::size_t>(c)] == best) {
      active_ = c;
      break;
    }
  }
  return active_;
}

}  // namespace appld
