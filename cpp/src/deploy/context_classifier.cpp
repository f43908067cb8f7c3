#include "appld/deploy/context_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

namespace appld {

namespace {

void requireFinite(const std::vector<double>& v, const std::string& what) {
  for (double x : v) {
    if (!std::isfinite(x)) throw Error("classifier: " + what + " holds non-finite values");
  }
}

}  // namespace

ContextClassifier::ContextClassifier(MlpWeights weights) : w_(std::move(weights)) {
  const std::size_t f = w_.scaler_mean.size();
  if (f == 0) throw Error("classifier: scaler_mean is empty");
  if (w_.scaler_scale.size() != f) {
    throw Error("classifier: scaler_scale has " + std::to_string(w_.scaler_scale.size()) +
                " entries, scaler_mean has " + std::to_string(f));
  }
  requireFinite(w_.scaler_mean, "scaler_mean");
  requireFinite(w_.scaler_scale, "scaler_scale");
  for (double s : w_.scaler_scale) {
    if (!(s > 0.0)) throw Error("classifier: scaler_scale must be positive");
  }
  const std::size_t k = w_.classes.size();
  if (k < 2) throw Error("classifier: classes must list at least two contexts");
  if (std::set<int>(w_.classes.begin(), w_.classes.end()).size() != k) {
    throw Error("classifier: classes must be distinct");
  }
  if (w_.output == MlpOutput::Logistic && k != 2) {
    throw Error("classifier: a logistic output needs exactly two classes, got " +
                std::to_string(k));
  }
  if (w_.output == MlpOutput::Softmax && k == 2) {
    throw Error("classifier: two classes need a logistic output, not softmax");
  }
  if (w_.layers.empty()) throw Error("classifier: coefs must be a non-empty list of layers");
  int width = static_cast<int>(f);
  for (std::size_t i = 0; i < w_.layers.size(); ++i) {
    const MlpLayer& l = w_.layers[i];
    const std::string name = "coefs[" + std::to_string(i) + "]";
    if (l.inputs != width) {
      throw Error("classifier: " + name + " must have " + std::to_string(width) +
                  " rows (the previous layer's width), got " + std::to_string(l.inputs));
    }
    if (l.outputs < 1) throw Error("classifier: " + name + " has no columns");
    if (l.weights.size() !=
        static_cast<std::size_t>(l.inputs) * static_cast<std::size_t>(l.outputs)) {
      throw Error("classifier: " + name + " has the wrong number of weights");
    }
    if (l.bias.size() != static_cast<std::size_t>(l.outputs)) {
      throw Error("classifier: intercepts[" + std::to_string(i) + "] must have " +
                  std::to_string(l.outputs) + " entries, got " + std::to_string(l.bias.size()));
    }
    requireFinite(l.weights, name);
    requireFinite(l.bias, "intercepts[" + std::to_string(i) + "]");
    width = l.outputs;
  }
  const int out_width = w_.output == MlpOutput::Logistic ? 1 : static_cast<int>(k);
  if (width != out_width) {
    throw Error("classifier: the output layer must have " + std::to_string(out_width) +
                " columns for " + std::to_string(k) + " classes, got " + std::to_string(width));
  }
}

const std::vector<double>& ContextClassifier::logits(const double* x) const {
  // Per thread, so that the planners sharing one model's classifier never race on it.
  thread_local std::vector<double> a, b;
  const std::size_t f = w_.scaler_mean.size();
  a.resize(f);
  for (std::size_t j = 0; j < f; ++j) a[j] = (x[j] - w_.scaler_mean[j]) / w_.scaler_scale[j];
  const std::size_t last = w_.layers.size() - 1;
  for (std::size_t i = 0; i <= last; ++i) {
    const MlpLayer& l = w_.layers[i];
    const auto n_out = static_cast<std::size_t>(l.outputs);
    b.assign(n_out, 0.0);
    // The same accumulation order as a row-vector times matrix product: row by row.
    for (std::size_t r = 0; r < static_cast<std::size_t>(l.inputs); ++r) {
      const double ar = a[r];
      const double* wr = l.weights.data() + r * n_out;
      for (std::size_t c = 0; c < n_out; ++c) b[c] += ar * wr[c];
    }
    for (std::size_t c = 0; c < n_out; ++c) {
      b[c] += l.bias[c];
      if (i != last) b[c] = std::max(b[c], 0.0);
    }
    std::swap(a, b);
  }
  return a;
}

int ContextClassifier::predict(const double* x) const {
  const std::vector<double>& z = logits(x);
  if (w_.output == MlpOutput::Logistic) return w_.classes[z[0] > 0.0 ? 1 : 0];
  const auto best = std::max_element(z.begin(), z.end());  // first maximum
  return w_.classes[static_cast<std::size_t>(best - z.begin())];
}

}  // namespace appld
