#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "appld/deploy/model_file.hpp"
#include "deploy_fixtures.hpp"

namespace {

using nlohmann::json;

// The error message of parsing `text`, or "" when it parses.
std::string errorOf(const std::string& text) {
  try {
    appld::parseModel(text, "m.json");
  } catch (const appld::Error& e) {
    return e.what();
  }
  return "";
}

std::string errorOf(const json& j) { return errorOf(j.dump()); }

#define EXPECT_ERROR_MENTIONS(expr, word)                                   \
  do {                                                                      \
    const std::string msg_ = (expr);                                        \
    EXPECT_NE(msg_.find(word), std::string::npos) << "message: " << msg_;   \
  } while (0)

}  // namespace

TEST(DeployModelFile, ReadsTheModel) {
  const appld::Model m = appld::parseModel(deploy_test::smallModel().dump());
  EXPECT_EQ(m.planner, "dwa");
  ASSERT_EQ(m.contexts.size(), 2u);
  EXPECT_EQ(m.contexts[1].name, "tight");
  EXPECT_DOUBLE_EQ(m.contexts[1].params[0], 0.3);
  EXPECT_EQ(m.contexts[1].params.size(), 8u);
  ASSERT_TRUE(m.classifier.has_value());
  EXPECT_EQ(m.classifier->features(), 2);
  EXPECT_EQ(m.feature_spec.bins, 2);
  EXPECT_DOUBLE_EQ(m.feature_spec.clip, 4.0);
  EXPECT_EQ(m.window, 3);
  EXPECT_EQ(m.scan.beams, 8);
  EXPECT_DOUBLE_EQ(m.scan.range_max, 30.0);
}

TEST(DeployModelFile, MissingFieldsAreNamed) {
  for (const char* key : {"window", "scan", "contexts", "classifier", "feature_spec", "planner", "param_names"}) {
    json j = deploy_test::smallModel();
    j.erase(key);
    EXPECT_ERROR_MENTIONS(errorOf(j), key);
  }
  json j = deploy_test::smallModel();
  j["scan"].erase("beams");
  EXPECT_ERROR_MENTIONS(errorOf(j), "scan.beams");
  j = deploy_test::smallModel();
  j["classifier"].erase("intercepts");
  EXPECT_ERROR_MENTIONS(errorOf(j), "classifier.intercepts");
  j = deploy_test::smallModel();
  j["contexts"][1]["params"].erase("pdist_scale");
  EXPECT_ERROR_MENTIONS(errorOf(j), "contexts[1].params");
  EXPECT_ERROR_MENTIONS(errorOf(j), "m.json");
}

TEST(DeployModelFile, TruncatedFileIsNotValidJson) {
  const std::string text = deploy_test::smallModel().dump(1);
  EXPECT_ERROR_MENTIONS(errorOf(text.substr(0, text.size() / 2)), "not valid JSON");
  EXPECT_ERROR_MENTIONS(errorOf(std::string("")), "not valid JSON");
}

TEST(DeployModelFile, WrongPlannerKind) {
  json j = deploy_test::smallModel();
  j["planner"] = "eband";  // with DWA's parameter names
  EXPECT_ERROR_MENTIONS(errorOf(j), "param_names do not match the eband planner");
  j["planner"] = "teb";
  EXPECT_ERROR_MENTIONS(errorOf(j), "planner");
  j = deploy_test::smallModel();
  j["format"] = "something.else";
  EXPECT_ERROR_MENTIONS(errorOf(j), "not an APPLD model");
}

TEST(DeployModelFile, TamperedValuesAreNamed) {
  json j = deploy_test::smallModel();
  j["contexts"][0]["params"]["max_vel_x"] = 9.0;
  EXPECT_ERROR_MENTIONS(errorOf(j), "max_vel_x");
  j = deploy_test::smallModel();
  j["contexts"][0]["params"]["vx_samples"] = 6.5;
  EXPECT_ERROR_MENTIONS(errorOf(j), "vx_samples");
  j = deploy_test::smallModel();
  j["classifier"]["classes"] = {0, 2};
  EXPECT_ERROR_MENTIONS(errorOf(j), "classifier.classes");
  j = deploy_test::smallModel();
  j["classifier"]["coefs"][1] = json::array({json::array({1.0, 2.0})});
  j["classifier"]["intercepts"][1] = {0.0, 0.0};
  EXPECT_ERROR_MENTIONS(errorOf(j), "output layer");
  j = deploy_test::smallModel();
  j["classifier"]["scaler_mean"][0] = "zero";
  EXPECT_ERROR_MENTIONS(errorOf(j), "classifier.scaler_mean[0]");
  j = deploy_test::smallModel();
  j["window"] = 0;
  EXPECT_ERROR_MENTIONS(errorOf(j), "window");
  j = deploy_test::smallModel();
  j["feature_spec"]["bins"] = 3;
  EXPECT_ERROR_MENTIONS(errorOf(j), "feature_spec");
}

TEST(DeployModelFile, SingleContextHasNoClassifierAndNanLossesAreFine) {
  json j = deploy_test::smallModel();
  j["contexts"].erase(1);
  j["classifier"] = nullptr;
  std::string text = j.dump();
  const std::string key = "\"no_context_loss\":0.3";
  text.replace(text.find(key), key.size(), "\"no_context_loss\":NaN");  // as Python writes it
  const appld::Model m = appld::parseModel(text);
  EXPECT_EQ(m.contexts.size(), 1u);
  EXPECT_FALSE(m.classifier.has_value());
}

TEST(DeployModelFile, LoadFromDisk) {
  EXPECT_ERROR_MENTIONS(
      [] {
        try {
          appld::loadModel("/nonexistent/model.json");
        } catch (const appld::Error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      "cannot be opened");
  const std::string path = testing::TempDir() + "appld_deploy_model.json";
  std::ofstream(path) << deploy_test::smallModel().dump(1);
  EXPECT_EQ(appld::loadModel(path).contexts.size(), 2u);
  std::remove(path.c_str());
}
