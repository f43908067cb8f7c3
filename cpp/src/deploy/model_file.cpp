#include "appld/deploy/model_file.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "appld/local_planner.hpp"

namespace appld {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "appld.model";
constexpr int kVersion = 1;
constexpr const char* kClassifierFormat = "appld.context_classifier";
constexpr int kClassifierVersion = 1;
constexpr long long kIntMin = std::numeric_limits<int>::min();
constexpr long long kIntMax = std::numeric_limits<int>::max();

// Python's json module writes NaN, Infinity and -Infinity (allow_nan=True), which strict
// JSON (and nlohmann) rejects. Outside strings each becomes a string no model field can
// hold (it starts with a NUL), so the reader tells a non-finite number, which only the
// losses may be, from a string or a null.
constexpr const char* kNonFiniteLiterals[] = {"-Infinity", "Infinity", "NaN"};
const std::string kNonFiniteMark("\0", 1);

std::string markNonFinite(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size())
        out += text[++i];
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    bool literal = false;
    for (const char* lit : kNonFiniteLiterals) {
      const std::size_t n = std::char_traits<char>::length(lit);
      if (text.compare(i, n, lit) == 0) {
        out += std::string("\"\\u0000") + lit + "\"";
        i += n - 1;
        literal = true;
        break;
      }
    }
    if (!literal) out += c;
  }
  return out;
}

// The value of a marked non-finite literal; false for anything else.
bool nonFinite(const json& v, double& x) {
  if (!v.is_string()) return false;
  const std::string& s = v.get_ref<const std::string&>();
  if (s.compare(0, 1, kNonFiniteMark) != 0) return false;
  const std::string lit = s.substr(1);
  x = lit == "NaN" ? std::numeric_limits<double>::quiet_NaN()
                   : (lit == "Infinity" ? 1.0 : -1.0) * std::numeric_limits<double>::infinity();
  return true;
}

// Field access with the field's dotted name in every error.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw Error("model file " + source_ + ": " + what);
  }

  const json& field(const json& obj, const std::string& key, const std::string& where) const {
    const std::string name = where.empty() ? key : where + "." + key;
    if (!obj.is_object())
      fail((where.empty() ? std::string("the model") : where) + " must be an object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail("missing field '" + name + "'");
    return *it;
  }

  double number(const json& v, const std::string& name) const {
    double x = 0.0;
    if (nonFinite(v, x)) fail(name + " must be finite");
    if (!v.is_number()) fail(name + " must be a number");
    x = v.get<double>();
    if (!std::isfinite(x)) fail(name + " must be finite");
    return x;
  }

  // A BC loss: any number, NaN and infinities included (Python's loader accepts them).
  double loss(const json& v, const std::string& name) const {
    double x = 0.0;
    if (nonFinite(v, x)) return x;
    if (!v.is_number()) fail(name + " must be a number");
    return v.get<double>();
  }

  // A JSON integer (Python's loader rejects 5.0 where it needs an int).
  int integer(const json& v, const std::string& name) const {
    if (!v.is_number_integer()) fail(name + " must be an integer");
    const bool fits = v.is_number_unsigned()
                          ? v.get<unsigned long long>() <= static_cast<unsigned long long>(kIntMax)
                          : v.get<long long>() >= kIntMin && v.get<long long>() <= kIntMax;
    if (!fits) fail(name + " is out of range");
    return v.get<int>();
  }

  const std::string& string(const json& v, const std::string& name) const {
    double x = 0.0;
    if (!v.is_string() || nonFinite(v, x)) fail(name + " must be a string");
    return v.get_ref<const std::string&>();
  }

  // An object with no keys but `known` (Python's loader rejects unknown ones).
  void onlyKeys(const json& obj, std::initializer_list<const char*> known,
                const std::string& name) const {
    std::string unknown;
    for (const auto& item : obj.items()) {
      bool ok = false;
      for (const char* k : known) ok = ok || item.key() == k;
      if (!ok) unknown += (unknown.empty() ? "'" : ", '") + item.key() + "'";
    }
    if (!unknown.empty()) fail(name + " has unknown keys " + unknown);
  }

  std::vector<double> vector(const json& v, const std::string& name) const {
    if (!v.is_array()) fail(name + " must be a list of numbers");
    std::vector<double> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(number(v[i], name + "[" + std::to_string(i) + "]"));
    return out;
  }

  // A matrix as a list of equal-length rows; returns row-major values.
  std::vector<double> matrix(const json& v, const std::string& name, int& rows, int& cols) const {
    if (!v.is_array() || v.empty()) fail(name + " must be a non-empty list of rows");
    rows = static_cast<int>(v.size());
    cols = -1;
    std::vector<double> out;
    for (std::size_t r = 0; r < v.size(); ++r) {
      const std::vector<double> row = vector(v[r], name + "[" + std::to_string(r) + "]");
      if (cols < 0) cols = static_cast<int>(row.size());
      if (static_cast<int>(row.size()) != cols) fail(name + " is not rectangular");
      out.insert(out.end(), row.begin(), row.end());
    }
    return out;
  }

 private:
  std::string source_;
};

ScanFeatureSpec featureSpec(const Reader& rd, const json& v, const std::string& name) {
  ScanFeatureSpec s;
  s.bins = rd.integer(rd.field(v, "bins", name), name + ".bins");
  s.clip = rd.number(rd.field(v, "clip", name), name + ".clip");
  rd.onlyKeys(v, {"bins", "clip"}, name);
  if (s.bins < 1) rd.fail(name + ".bins must be at least 1");
  if (!(s.clip > 0.0)) rd.fail(name + ".clip must be positive");
  return s;
}

// A {name: value} mapping holding exactly the planner's parameters, within their bounds.
std::vector<double> params(const Reader& rd, const json& v, const std::string& name,
                           const std::vector<ParamSpec>& spec) {
  if (!v.is_object()) rd.fail(name + " must be a mapping of parameter names to values");
  bool exact = v.size() == spec.size();
  std::string want;
  for (const ParamSpec& p : spec) {
    want += (want.empty() ? "" : ", ") + p.name;
    exact = exact && v.contains(p.name);
  }
  if (!exact) {
    std::string got;
    for (const auto& item : v.items()) got += (got.empty() ? "" : ", ") + item.key();
    rd.fail(name + " must hold exactly the parameters " + want + "; got " +
            (got.empty() ? "none" : got));
  }
  std::vector<double> out;
  for (const ParamSpec& p : spec) out.push_back(rd.number(v[p.name], name + "." + p.name));
  try {
    validateParams(spec, out);
  } catch (const Error& e) {
    rd.fail(name + ": " + e.what());
  }
  return out;
}

// Where a context occurred: a non-empty list of [t0, t1] with t0 < t1.
void segments(const Reader& rd, const json& v, const std::string& name) {
  if (!v.is_array() || v.empty()) rd.fail(name + " must be a non-empty list of [t0, t1]");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string where = name + "[" + std::to_string(i) + "]";
    if (!v[i].is_array() || v[i].size() != 2) rd.fail(where + " must be a [t0, t1] pair");
    const double t0 = rd.number(v[i][0], where + "[0]");
    const double t1 = rd.number(v[i][1], where + "[1]");
    if (!(t0 < t1)) rd.fail(where + " must have t0 < t1");
  }
}

ContextClassifier classifier(const Reader& rd, const json& c, std::size_t n_contexts,
                             const ScanFeatureSpec& fspec) {
  const std::string w = "classifier";
  if (!c.is_object()) rd.fail("classifier must be an object (or null for a single context)");
  rd.onlyKeys(c,
              {"format", "version", "feature_spec", "n_features", "classes", "activation",
               "output_activation", "scaler_mean", "scaler_scale", "coefs", "intercepts"},
              w);
  if (rd.string(rd.field(c, "format", w), "classifier.format") != kClassifierFormat) {
    rd.fail(std::string("classifier.format must be '") + kClassifierFormat + "'");
  }
  if (rd.integer(rd.field(c, "version", w), "classifier.version") != kClassifierVersion) {
    rd.fail("classifier.version must be " + std::to_string(kClassifierVersion));
  }
  const json& cs = rd.field(c, "feature_spec", w);
  if (!cs.is_null()) {
    const ScanFeatureSpec s = featureSpec(rd, cs, "classifier.feature_spec");
    if (s.bins != fspec.bins || s.clip != fspec.clip)
      rd.fail("classifier.feature_spec differs from feature_spec");
  }
  const int nf = rd.integer(rd.field(c, "n_features", w), "classifier.n_features");
  if (nf != fspec.bins) {
    rd.fail("classifier.n_features (" + std::to_string(nf) + ") must equal feature_spec.bins (" +
            std::to_string(fspec.bins) + ")");
  }
  MlpWeights m;
  const json& classes = rd.field(c, "classes", w);
  if (!classes.is_array()) rd.fail("classifier.classes must be a list of integers");
  std::vector<bool> seen(n_contexts, false);
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (!classes[i].is_number_integer()) rd.fail("classifier.classes must be a list of integers");
    const int k = rd.integer(classes[i], "classifier.classes[" + std::to_string(i) + "]");
    if (k < 0 || static_cast<std::size_t>(k) >= n_contexts || seen[static_cast<std::size_t>(k)]) {
      rd.fail("classifier.classes must be the contexts 0.." + std::to_string(n_contexts - 1) +
              " (each once)");
    }
    seen[static_cast<std::size_t>(k)] = true;
    m.classes.push_back(k);
  }
  if (m.classes.size() != n_contexts) {
    rd.fail("classifier.classes must be the contexts 0.." + std::to_string(n_contexts - 1) +
            " (each once)");
  }
  if (rd.string(rd.field(c, "activation", w), "classifier.activation") != "relu") {
    rd.fail("classifier.activation must be 'relu'");
  }
  const std::string& out =
      rd.string(rd.field(c, "output_activation", w), "classifier.output_activation");
  const std::string want = n_contexts == 2 ? "logistic" : "softmax";
  if (out != want) {
    rd.fail("classifier.output_activation must be '" + want + "' for " +
            std::to_string(n_contexts) + " classes, got '" + out + "'");
  }
  m.output = out == "logistic" ? MlpOutput::Logistic : MlpOutput::Softmax;
  m.scaler_mean = rd.vector(rd.field(c, "scaler_mean", w), "classifier.scaler_mean");
  m.scaler_scale = rd.vector(rd.field(c, "scaler_scale", w), "classifier.scaler_scale");
  if (m.scaler_mean.size() != static_cast<std::size_t>(nf) ||
      m.scaler_scale.size() != static_cast<std::size_t>(nf)) {
    rd.fail("classifier.scaler_mean and scaler_scale must have n_features = " + std::to_string(nf) +
            " entries");
  }
  const json& coefs = rd.field(c, "coefs", w);
  const json& intercepts = rd.field(c, "intercepts", w);
  if (!coefs.is_array() || coefs.empty())
    rd.fail("classifier.coefs must be a non-empty list of layers");
  if (!intercepts.is_array() || intercepts.size() != coefs.size()) {
    rd.fail("classifier.intercepts must have one vector per layer of coefs");
  }
  for (std::size_t i = 0; i < coefs.size(); ++i) {
    MlpLayer l;
    l.weights =
        rd.matrix(coefs[i], "classifier.coefs[" + std::to_string(i) + "]", l.inputs, l.outputs);
    l.bias = rd.vector(intercepts[i], "classifier.intercepts[" + std::to_string(i) + "]");
    m.layers.push_back(std::move(l));
  }
  try {
    return ContextClassifier(std::move(m));
  } catch (const Error& e) {
    rd.fail(e.what());
  }
}

}  // namespace

Model parseModel(const std::string& json_text, const std::string& source) {
  const Reader rd(source);
  json d;
  try {
    d = json::parse(markNonFinite(json_text));
  } catch (const json::parse_error& e) {
    rd.fail(std::string("is not valid JSON (truncated?): ") + e.what());
  }
  if (!d.is_object()) rd.fail("the model must be a JSON object");
  const auto fmt = d.find("format");
  if (fmt == d.end() || !fmt->is_string() || fmt->get<std::string>() != kFormat) {
    rd.fail(std::string("not an APPLD model (field 'format' must be '") + kFormat + "')");
  }
  const json& version = rd.field(d, "version", "");
  if (!version.is_number() || version.get<double>() != kVersion) {
    rd.fail("unsupported model version (field 'version' must be " + std::to_string(kVersion) + ")");
  }
  Model m;
  m.planner = rd.string(rd.field(d, "planner", ""), "planner");
  std::vector<ParamSpec> robot_spec;
  try {
    plannerSpec(m.planner);
  } catch (const Error& e) {
    rd.fail(std::string("planner: ") + e.what());
  }
  try {
    const auto robot = d.find("robot");
    m.robot = robot == d.end() ? RobotProfile::forPlanner(m.planner)
                               : RobotProfile::fromJson(robot->dump());
    robot_spec = m.robot.spec(m.planner);
  } catch (const Error& e) {
    rd.fail(std::string("robot: ") + e.what());
  }
  const std::vector<ParamSpec>* spec = &robot_spec;
  const json& names = rd.field(d, "param_names", "");
  if (!names.is_array()) rd.fail("param_names must be a list of strings");
  bool match = names.size() == spec->size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    m.param_names.push_back(rd.string(names[i], "param_names[" + std::to_string(i) + "]"));
    if (match && m.param_names.back() != (*spec)[i].name) match = false;
  }
  if (!match) {
    std::string want;
    for (const ParamSpec& p : *spec) want += (want.empty() ? "" : ", ") + p.name;
    rd.fail("param_names do not match the " + m.planner + " planner's parameters (" + want + ")");
  }
  m.default_params = params(rd, rd.field(d, "default_params", ""), "default_params", *spec);
  const json& no_context = rd.field(d, "no_context", "");
  m.no_context_params =
      params(rd, rd.field(no_context, "params", "no_context"), "no_context.params", *spec);
  rd.loss(rd.field(no_context, "loss", "no_context"), "no_context.loss");
  const json& contexts = rd.field(d, "contexts", "");
  if (!contexts.is_array() || contexts.empty()) rd.fail("contexts must be a non-empty list");
  for (std::size_t k = 0; k < contexts.size(); ++k) {
    const std::string where = "contexts[" + std::to_string(k) + "]";
    const json& ck = contexts[k];
    ModelContext c;
    c.name = rd.string(rd.field(ck, "name", where), where + ".name");
    c.params = params(rd, rd.field(ck, "params", where), where + ".params", *spec);
    segments(rd, rd.field(ck, "segments", where), where + ".segments");
    for (const char* loss : {"loss", "default_loss", "no_context_loss"}) {
      rd.loss(rd.field(ck, loss, where), where + "." + loss);
    }
    m.contexts.push_back(std::move(c));
  }
  m.feature_spec = featureSpec(rd, rd.field(d, "feature_spec", ""), "feature_spec");
  const json& clf = rd.field(d, "classifier", "");
  if (m.contexts.size() > 1) m.classifier = classifier(rd, clf, m.contexts.size(), m.feature_spec);
  m.window = rd.integer(rd.field(d, "window", ""), "window");
  if (m.window < 1) rd.fail("window must be >= 1");
  const json& scan = rd.field(d, "scan", "");
  m.scan.beams = rd.integer(rd.field(scan, "beams", "scan"), "scan.beams");
  m.scan.angle_min = rd.number(rd.field(scan, "angle_min", "scan"), "scan.angle_min");
  m.scan.angle_increment =
      rd.number(rd.field(scan, "angle_increment", "scan"), "scan.angle_increment");
  m.scan.range_min = rd.number(rd.field(scan, "range_min", "scan"), "scan.range_min");
  m.scan.range_max = rd.number(rd.field(scan, "range_max", "scan"), "scan.range_max");
  if (m.scan.beams < m.feature_spec.bins) {
    rd.fail("scan.beams (" + std::to_string(m.scan.beams) +
            ") must be at least feature_spec.bins (" + std::to_string(m.feature_spec.bins) + ")");
  }
  return m;
}

Model loadModel(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error("model file " + path + " cannot be opened (does it exist?)");
  std::ostringstream text;
  text << f.rdbuf();
  return parseModel(text.str(), path);
}

int predictFeatures(const Model& model, const double* features) {
  return model.classifier ? model.classifier->predict(features) : 0;
}

int predictScan(const Model& model, const double* ranges, double* features) {
  if (!model.classifier) return 0;
  scanFeatures(ranges, model.scan.beams, model.scan.range_min, model.scan.range_max,
               model.feature_spec, features);
  return model.classifier->predict(features);
}

}  // namespace appld
