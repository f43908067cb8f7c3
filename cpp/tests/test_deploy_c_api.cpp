#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "appld/appld.h"
#include "appld/deploy/mode_filter.hpp"
#include "deploy_fixtures.hpp"

namespace {

using nlohmann::json;

appld_model* parse(const json& j) {
  appld_model* m = nullptr;
  EXPECT_EQ(appld_model_parse(j.dump().c_str(), &m), APPLD_OK) << appld_last_error();
  return m;
}

bool errorMentions(const std::string& word) {
  return std::string(appld_last_error()).find(word) != std::string::npos;
}

std::vector<int32_t> modeFilter(const std::vector<int32_t>& predictions, int32_t window) {
  std::vector<int32_t> out(predictions.size(), -9);
  EXPECT_EQ(appld_mode_filter(predictions.data(), static_cast<int64_t>(predictions.size()), window,
                              out.data()),
            APPLD_OK)
      << appld_last_error();
  return out;
}

}  // namespace

TEST(DeployCApi, DefaultAndNoContextThetaNamesAndFeatureSpec) {
  json j = deploy_test::smallModel();
  j["default_params"] = deploy_test::dwaParams(0.6);
  j["no_context"]["params"] = deploy_test::dwaParams(0.7);
  appld_model* m = parse(j);
  double theta[8];
  ASSERT_EQ(appld_model_default_params(m, theta, 8), APPLD_OK);
  EXPECT_EQ(theta[0], 0.6);
  EXPECT_EQ(theta[3], 20.0);
  ASSERT_EQ(appld_model_no_context_params(m, theta, 8), APPLD_OK);
  EXPECT_EQ(theta[0], 0.7);
  EXPECT_EQ(appld_model_default_params(m, theta, 5), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("values_out has 5 entries, the dwa planner has 8 parameters"));
  EXPECT_EQ(appld_model_no_context_params(m, nullptr, 8), APPLD_ERR_INVALID);

  const char* name = nullptr;
  ASSERT_EQ(appld_model_context_name(m, 0, &name), APPLD_OK);
  EXPECT_STREQ(name, "open");
  ASSERT_EQ(appld_model_context_name(m, 1, &name), APPLD_OK);
  EXPECT_STREQ(name, "tight");
  EXPECT_EQ(appld_model_context_name(m, 2, &name), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("context 2 is not in 0..1"));

  int32_t bins = 0;
  double clip = 0.0;
  ASSERT_EQ(appld_model_feature_spec(m, &bins, &clip), APPLD_OK);
  EXPECT_EQ(bins, 2);
  EXPECT_EQ(clip, 4.0);
  EXPECT_EQ(appld_model_feature_spec(m, nullptr, nullptr), APPLD_OK);
  EXPECT_EQ(appld_model_feature_spec(nullptr, &bins, &clip), APPLD_ERR_INVALID);
  appld_model_destroy(m);
}

TEST(DeployCApi, PredictsScansAndFeaturesThroughTheClassifier) {
  appld_model* m = parse(deploy_test::smallModel());
  // Context 1 when the nearest return in beams 0-3 (the first of 2 sectors, clip 4 m)
  // is closer than 2 m.
  std::vector<double> scans(5 * 8, INFINITY);
  scans[0 * 8 + 1] = 1.0;
  scans[2 * 8 + 2] = 1.9;
  scans[3 * 8 + 2] = 2.1;
  scans[4 * 8 + 5] = 0.5;  // the second sector
  std::vector<int32_t> contexts(5, -1);
  ASSERT_EQ(appld_model_predict_scans(m, scans.data(), 5, 8, contexts.data()), APPLD_OK)
      << appld_last_error();
  EXPECT_EQ(contexts, (std::vector<int32_t>{1, 0, 1, 0, 0}));
  // The adaptive planner's raw prediction agrees scan by scan.
  appld_adaptive* a = nullptr;
  ASSERT_EQ(appld_adaptive_create(m, &a), APPLD_OK);
  for (int i = 0; i < 5; ++i) {
    int32_t raw = -1;
    ASSERT_EQ(appld_adaptive_classify(a, scans.data() + 8 * i, 8, &raw, nullptr), APPLD_OK);
    EXPECT_EQ(raw, contexts[i]) << i;
  }
  appld_adaptive_destroy(a);

  // hidden = relu(1 - f0), logit = hidden - 0.5: context 1 iff f0 < 0.5 (0.5 itself: z = 0).
  const double features[] = {0.4, 1.0, 0.6, 0.1, 0.5, 0.0};
  ASSERT_EQ(appld_model_predict_features(m, features, 3, 2, contexts.data()), APPLD_OK)
      << appld_last_error();
  EXPECT_EQ(std::vector<int32_t>(contexts.begin(), contexts.begin() + 3),
            (std::vector<int32_t>{1, 0, 0}));
  EXPECT_EQ(appld_model_predict_scans(m, scans.data(), 0, 8, nullptr), APPLD_OK);
  EXPECT_EQ(appld_model_predict_features(m, nullptr, 0, 2, nullptr), APPLD_OK);
  appld_model_destroy(m);
}

TEST(DeployCApi, SingleContextModelPredictsZero) {
  json j = deploy_test::smallModel();
  j["contexts"].erase(1);
  j["classifier"] = nullptr;
  appld_model* m = parse(j);
  std::vector<double> scans(2 * 8, 0.5);
  std::vector<int32_t> contexts(2, -1);
  ASSERT_EQ(appld_model_predict_scans(m, scans.data(), 2, 8, contexts.data()), APPLD_OK);
  EXPECT_EQ(contexts, (std::vector<int32_t>{0, 0}));
  contexts = {-1, -1};
  const double features[] = {0.1, 0.1, 0.9, 0.9};
  ASSERT_EQ(appld_model_predict_features(m, features, 2, 2, contexts.data()), APPLD_OK);
  EXPECT_EQ(contexts, (std::vector<int32_t>{0, 0}));
  appld_model_destroy(m);
}

TEST(DeployCApi, PredictionInputErrorsNameTheNumbers) {
  appld_model* m = parse(deploy_test::smallModel());
  std::vector<double> scans(720, INFINITY);
  int32_t context = -1;
  EXPECT_EQ(appld_model_predict_scans(m, scans.data(), 1, 720, &context), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("the scans have 720 beams, the model was trained on 8-beam scans"))
      << appld_last_error();
  EXPECT_EQ(appld_model_predict_scans(m, scans.data(), -1, 8, &context), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("n_scans is negative"));
  EXPECT_EQ(appld_model_predict_scans(m, nullptr, 1, 8, &context), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("ranges is NULL"));
  const double features[] = {0.5, 0.5, NAN, 0.5, 0.5, 0.5};
  EXPECT_EQ(appld_model_predict_features(m, features, 2, 3, &context), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("the features have 3 bins, the model's feature spec has 2"))
      << appld_last_error();
  int32_t out[3];
  EXPECT_EQ(appld_model_predict_features(m, features, 3, 2, out), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("features[1][0] is not finite")) << appld_last_error();
  EXPECT_EQ(appld_model_predict_features(m, features, 1, 2, nullptr), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("contexts_out is NULL"));
  appld_model_destroy(m);
}

TEST(DeployCApi, ModeFilterOverASequence) {
  // Window 3: a tie keeps the active context; 2 of 3 switches.
  EXPECT_EQ(modeFilter({0, 1, 1, 2, 2, 0, 2, 1}, 3),
            (std::vector<int32_t>{0, 0, 1, 1, 2, 2, 2, 2}));
  // Window 2: at [1, 2] the active 0 is not tied, so the most recent of the tie wins.
  EXPECT_EQ(modeFilter({0, 0, 1, 2}, 2), (std::vector<int32_t>{0, 0, 0, 2}));
  EXPECT_EQ(modeFilter({4, 5, 6}, 1), (std::vector<int32_t>{4, 5, 6}));
  EXPECT_EQ(modeFilter({7, 1000000000, 1000000000}, 3), (std::vector<int32_t>{7, 7, 1000000000}));
  // The same as feeding appld::ModeFilter one by one.
  std::mt19937 rng(3);
  std::vector<int32_t> predictions(500);
  for (int32_t& p : predictions) p = static_cast<int32_t>(rng() % 4);
  appld::ModeFilter filter(5);
  std::vector<int32_t> expected;
  for (int32_t p : predictions) expected.push_back(filter.update(p));
  EXPECT_EQ(modeFilter(predictions, 5), expected);
  EXPECT_EQ(appld_mode_filter(nullptr, 0, 3, nullptr), APPLD_OK);
}

TEST(DeployCApi, ModeFilterErrors) {
  const int32_t predictions[] = {0, 1, -1, 2};
  int32_t out[4];
  EXPECT_EQ(appld_mode_filter(predictions, 4, 0, out), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("window must be at least 1, got 0")) << appld_last_error();
  EXPECT_EQ(appld_mode_filter(predictions, 4, 3, out), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("predictions[2] is -1")) << appld_last_error();
  EXPECT_EQ(appld_mode_filter(predictions, -2, 3, out), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("n is negative"));
  EXPECT_EQ(appld_mode_filter(predictions, 2, 3, nullptr), APPLD_ERR_INVALID);
  EXPECT_TRUE(errorMentions("out is NULL"));
}
