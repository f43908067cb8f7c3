// The tuned model as the robot reads it: the JSON file Python's Model.save writes
// (layout in python/appld/model.py), parsed with nlohmann::json and checked as strictly
// as Python's load_model checks it, so a truncated, tampered or hand-edited file fails
// at load time with an appld::Error naming the field instead of misbehaving in the
// control loop. Only what deployment needs is kept: the planner kind, theta per context
// (validated against the planner's parameter space), the classifier, the feature
// definition, the mode filter window and the scan geometry the classifier was trained on.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "appld/deploy/context_classifier.hpp"
#include "appld/scan_features.hpp"

namespace appld {

struct ModelContext {
  std::string name;
  std::vector<double> params;  // in the planner's spec order
};

struct ModelScan {
  int beams = 0;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
};

struct Model {
  std::string planner;  // "dwa" | "eband"
  std::vector<std::string> param_names;
  std::vector<ModelContext> contexts;           // >= 1
  std::optional<ContextClassifier> classifier;  // empty for a single-context model
  ScanFeatureSpec feature_spec;
  int window = 1;
  ModelScan scan;
};

// Both throw appld::Error: "model file <source>: <field> ..." for a missing or malformed
// field, a parameter outside its bounds, classes that are not the contexts 0..K-1;
// "... is not valid JSON (truncated?)" for a parse error. NaN/Infinity literals (which
// Python's json writes) are read as null, so they are an error only where a number is
// needed.
APPLD_API Model parseModel(const std::string& json_text, const std::string& source = "<string>");
APPLD_API Model loadModel(const std::string& path);

}  // namespace appld
