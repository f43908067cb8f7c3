#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <utility>

#include "appld/deploy/model_file.hpp"
#include "appld/local_planner.hpp"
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

// The error of the small model with the value at a JSON pointer replaced, or removed.
std::string errorWith(const char* pointer, const json& value) {
  json j = deploy_test::smallModel();
  j[json::json_pointer(pointer)] = value;
  return errorOf(j);
}

std::string errorWithout(const std::string& pointer) {
  json j = deploy_test::smallModel();
  const json::json_pointer p(pointer);
  j[p.parent_pointer()].erase(p.back());
  return errorOf(j);
}

#define EXPECT_ERROR_MENTIONS(expr, word)                                 \
  do {                                                                    \
    const std::string msg_ = (expr);                                      \
    EXPECT_NE(msg_.find(word), std::string::npos) << "message: " << msg_; \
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
  EXPECT_EQ(m.default_params, appld::defaultParams(appld::plannerSpec("dwa")));
  EXPECT_EQ(m.no_context_params, m.default_params);
}

TEST(DeployModelFile, MissingFieldsAreNamed) {
  for (const char* key :
       {"window", "scan", "contexts", "classifier", "feature_spec", "planner", "param_names"}) {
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

TEST(DeployModelFile, SingleContextHasNoClassifierAndNonFiniteLossesAreFine) {
  json j = deploy_test::smallModel();
  j["contexts"].erase(1);
  j["classifier"] = nullptr;
  j["no_context"]["loss"] = 0.4;
  j["contexts"][0]["name"] = "NaN -Infinity";  // not a number literal inside a string
  std::string text = j.dump();
  // As Python's json writes them.
  for (const auto& [key, literal] :
       {std::pair<std::string, std::string>{"\"no_context_loss\":0.3", "NaN"},
        {"\"default_loss\":0.2", "Infinity"},
        {"\"loss\":0.4", "-Infinity"}}) {
    ASSERT_NE(text.find(key), std::string::npos) << key;
    text.replace(text.find(key), key.size(), key.substr(0, key.find(':') + 1) + literal);
  }
  const appld::Model m = appld::parseModel(text);
  EXPECT_EQ(m.contexts.size(), 1u);
  EXPECT_EQ(m.contexts[0].name, "NaN -Infinity");
  EXPECT_FALSE(m.classifier.has_value());
}

TEST(DeployModelFile, NonFiniteLiteralsAreErrorsOutsideTheLosses) {
  std::string text = deploy_test::smallModel().dump();
  const std::string key = "\"window\":3";
  text.replace(text.find(key), key.size(), "\"window\":NaN");
  EXPECT_ERROR_MENTIONS(errorOf(text), "window must be an integer");
  text = deploy_test::smallModel().dump();
  const std::string clip = "\"clip\":4.0";
  text.replace(text.rfind(clip), clip.size(), "\"clip\":Infinity");
  EXPECT_ERROR_MENTIONS(errorOf(text), "feature_spec.clip must be finite");
  text = deploy_test::smallModel().dump();
  const std::string name = "\"name\":\"open\"";
  text.replace(text.find(name), name.size(), "\"name\":NaN");
  EXPECT_ERROR_MENTIONS(errorOf(text), "contexts[0].name must be a string");
}

TEST(DeployModelFile, DefaultAndNoContextThetaAreChecked) {
  EXPECT_ERROR_MENTIONS(errorWithout("/default_params"), "missing field 'default_params'");
  EXPECT_ERROR_MENTIONS(errorWithout("/no_context"), "missing field 'no_context'");
  EXPECT_ERROR_MENTIONS(errorWithout("/no_context/loss"), "missing field 'no_context.loss'");
  EXPECT_ERROR_MENTIONS(errorWith("/default_params/max_vel_x", 9.0),
                        "default_params: parameter max_vel_x = 9 is outside its bounds");
  EXPECT_ERROR_MENTIONS(errorWith("/default_params/teb_weight", 1.0),
                        "default_params must hold exactly the parameters max_vel_x, max_vel_theta");
  EXPECT_ERROR_MENTIONS(errorWith("/default_params", {1, 2}), "default_params must be a mapping");
  EXPECT_ERROR_MENTIONS(errorWith("/no_context/params/vtheta_samples", 20.5),
                        "no_context.params: parameter vtheta_samples = 20.5 must be an integer");
  EXPECT_ERROR_MENTIONS(errorWith("/no_context/params/gdist_scale", "one"),
                        "no_context.params.gdist_scale must be a number");
  EXPECT_ERROR_MENTIONS(errorWith("/no_context/loss", nullptr), "no_context.loss must be a number");
}

TEST(DeployModelFile, SegmentsAndLossesAreChecked) {
  const char* segments = "/contexts/1/segments";
  const std::string where = "contexts[1].segments";
  EXPECT_ERROR_MENTIONS(errorWith(segments, json::array()),
                        where + " must be a non-empty list of [t0, t1]");
  EXPECT_ERROR_MENTIONS(errorWith(segments, json::parse("[[1.0]]")),
                        where + "[0] must be a [t0, t1] pair");
  EXPECT_ERROR_MENTIONS(errorWith(segments, json::parse("[[0, 1], [3, 2]]")),
                        where + "[1] must have t0 < t1");
  EXPECT_ERROR_MENTIONS(errorWith(segments, json::parse(R"([["a", 1]])")),
                        where + "[0][0] must be a number");
  for (const std::string loss : {"loss", "default_loss", "no_context_loss"}) {
    const std::string pointer = "/contexts/1/" + loss;
    EXPECT_ERROR_MENTIONS(errorWithout(pointer), "missing field 'contexts[1]." + loss + "'");
    EXPECT_ERROR_MENTIONS(errorWith(pointer.c_str(), true),
                          "contexts[1]." + loss + " must be a number");
  }
}

TEST(DeployModelFile, UnknownKeysAndNonIntegersAreNamed) {
  EXPECT_ERROR_MENTIONS(errorWith("/feature_spec/bin", 2), "feature_spec has unknown keys 'bin'");
  EXPECT_ERROR_MENTIONS(errorWith("/classifier/hidden", 1), "classifier has unknown keys 'hidden'");
  EXPECT_ERROR_MENTIONS(errorWith("/classifier/feature_spec/scale", 1),
                        "classifier.feature_spec has unknown keys 'scale'");
  EXPECT_ERROR_MENTIONS(errorWith("/window", 3.0), "window must be an integer");
  EXPECT_ERROR_MENTIONS(errorWith("/feature_spec/bins", 2.0),
                        "feature_spec.bins must be an integer");
  EXPECT_EQ(errorWith("/version", 1.0), "");  // Python's loader compares with ==
  EXPECT_ERROR_MENTIONS(errorWith("/version", 2), "unsupported model version");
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
