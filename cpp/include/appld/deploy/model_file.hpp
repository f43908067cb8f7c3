// The tuned model as the robot reads it: the JSON file Python's Model.save writes
// (Python's model module documents the layout), parsed with nlohmann::json and checked
// field by field as Python's loader checks it (so that Python can leave the checking to
// this parser, through the C ABI): a truncated, tampered or hand-edited file fails at
// load time with an appld::Error naming the field instead of misbehaving in the control
// loop. Every field but the free-form `report` is checked. Kept is what deployment and
// Python read back: the planner kind, theta per context and the default and no-context
// theta (all validated against the planner's parameter space), the classifier, the
// feature definition, the mode filter window and the scan geometry the classifier was
// trained on; the segments and BC losses are checked, not kept.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "appld/deploy/context_classifier.hpp"
#include "appld/robot_profile.hpp"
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
  // The robot it was tuned for (the file's "robot"; a file without one, written before
  // profiles existed, gets the planner's built-in robot). Every theta is checked against
  // this robot's parameter space.
  RobotProfile robot;
  std::vector<std::string> param_names;
  std::vector<double> default_params;           // in the planner's spec order
  std::vector<double> no_context_params;        // one theta for the whole demonstration
  std::vector<ModelContext> contexts;           // >= 1
  std::optional<ContextClassifier> classifier;  // empty for a single-context model
  ScanFeatureSpec feature_spec;
  int window = 1;
  ModelScan scan;
};

// Both throw appld::Error: "model file <source>: <field> ..." for a missing, malformed
// or unknown field, a parameter outside its bounds, classes that are not the contexts
// 0..K-1; "... is not valid JSON (truncated?)" for a parse error. NaN and Infinity
// literals (which Python's json writes) are accepted where Python's loader accepts
// them, in the BC losses, and are an error ("must be finite") wherever else a number
// is needed.
APPLD_API Model parseModel(const std::string& json_text, const std::string& source = "<string>");
APPLD_API Model loadModel(const std::string& path);

// f_phi's context (no mode filter) for one row of feature_spec.bins features; 0 for a
// single-context model, which has no classifier.
APPLD_API int predictFeatures(const Model& model, const double* features);
// The same for one scan of scan.beams ranges, its features computed with the model's
// feature spec and range limits into `features` (feature_spec.bins values of scratch),
// as the adaptive planner does every cycle.
APPLD_API int predictScan(const Model& model, const double* ranges, double* features);

}  // namespace appld
