#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <map>
#include <random>
#include <vector>

#include "appld/deploy/mode_filter.hpp"

namespace {

std::vector<int> run(int window, const std::vector<int>& predictions) {
  appld::ModeFilter f(window);
  std::vector<int> out;
  for (int p : predictions) out.push_back(f.update(p));
  return out;
}

// The Python reference filter's update (python/tests/reference.py), transcribed literally.
struct Reference {
  int window;
  std::deque<int> buf;
  int active = -1;
  int update(int p) {
    if (static_cast<int>(buf.size()) == window) buf.pop_front();
    buf.push_back(p);
    std::map<int, int> counts;
    for (int c : buf) ++counts[c];
    int best = 0;
    for (const auto& kv : counts) best = std::max(best, kv.second);
    std::vector<int> tied;
    for (const auto& kv : counts)
      if (kv.second == best) tied.push_back(kv.first);
    if (tied.size() == 1) {
      active = tied[0];
    } else if (std::find(tied.begin(), tied.end(), active) == tied.end()) {
      for (auto it = buf.rbegin(); it != buf.rend(); ++it) {
        if (std::find(tied.begin(), tied.end(), *it) != tied.end()) {
          active = *it;
          break;
        }
      }
    }
    return active;
  }
};

}  // namespace

TEST(DeployModeFilter, ASingleSpuriousPredictionDoesNotSwitch) {
  const std::vector<int> out = run(5, {0, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0});
  for (int c : out) EXPECT_EQ(c, 0);
}

TEST(DeployModeFilter, PConsecutivePredictionsSwitch) {
  const int p = 5;
  std::vector<int> in(p, 0);
  in.insert(in.end(), p, 1);
  const std::vector<int> out = run(p, in);
  EXPECT_EQ(out[p], 0);  // the first 1 alone does not switch
  EXPECT_EQ(out[p + 1], 0);
  EXPECT_EQ(out[p + 2], 1);  // 3 of the last 5: a strict majority
  EXPECT_EQ(out.back(), 1);  // after p consecutive, certainly switched
}

TEST(DeployModeFilter, TieKeepsTheActiveContext) {
  // window 4: [0 0 1 1] is a tie and 0 is active: stay; [0 1 1 1]: switch.
  EXPECT_EQ(run(4, {0, 0, 1, 1}), (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(run(4, {0, 0, 1, 1, 1}).back(), 1);
}

TEST(DeployModeFilter, TieWithoutTheActiveTakesTheMostRecent) {
  // window 2: [0 1] tie, 0 active stays; [1 2] tie without 0: the newer, 2.
  EXPECT_EQ(run(2, {0, 1, 2}), (std::vector<int>{0, 0, 2}));
  // window 4: [0 1 2 3] ... then [1 2 3 1]: 1 is the unique top.
  EXPECT_EQ(run(4, {0, 1, 2, 3, 1}), (std::vector<int>{0, 0, 0, 0, 1}));
}

TEST(DeployModeFilter, ModeOverWhatIsSeenBeforeTheWindowFills) {
  EXPECT_EQ(run(5, {1, 0, 0}), (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(run(1, {3, 1, 2, 2}), (std::vector<int>{3, 1, 2, 2}));  // window 1: identity
}

TEST(DeployModeFilter, MatchesPythonsRuleOnRandomSequences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int window = 1 + static_cast<int>(rng() % 7);
    const int k = 1 + static_cast<int>(rng() % 4);
    appld::ModeFilter f(window);
    Reference ref{window, {}, -1};
    for (int i = 0; i < 60; ++i) {
      const int p = static_cast<int>(rng() % static_cast<unsigned>(k));
      ASSERT_EQ(f.update(p), ref.update(p)) << "trial " << trial << " step " << i;
    }
  }
}

TEST(DeployModeFilter, ResetAndBadInput) {
  appld::ModeFilter f(3);
  EXPECT_EQ(f.active(), -1);
  f.update(2);
  f.update(2);
  f.reset();
  EXPECT_EQ(f.active(), -1);
  EXPECT_EQ(f.update(1), 1);
  EXPECT_THROW(f.update(-1), appld::Error);
  EXPECT_THROW(appld::ModeFilter(0), appld::Error);
}
