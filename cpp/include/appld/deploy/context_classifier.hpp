// The context classifier f_phi at deployment: the forward pass of the scikit-learn MLP
// that Python trains and exports (its ContextClassifier.to_dict documents the layout),
// so the robot recognises contexts without Python. Standardise the features, apply the ReLU
// hidden layers, then the output layer; the decision is taken on the logits (softmax:
// the first maximum; logistic: class 1 when z > 0), which is the decision
// scikit-learn's predict makes except for logits that agree to within rounding.
#pragma once

#include <vector>

#include "appld/types.hpp"

namespace appld {

// One affine layer: y = x * weights + bias, weights row-major inputs x outputs.
struct MlpLayer {
  int inputs = 0;
  int outputs = 0;
  std::vector<double> weights;
  std::vector<double> bias;
};

enum class MlpOutput { Softmax, Logistic };

struct MlpWeights {
  std::vector<double> scaler_mean;   // F
  std::vector<double> scaler_scale;  // F, all > 0
  std::vector<MlpLayer> layers;      // hidden layers (ReLU) then the output layer
  std::vector<int> classes;          // K >= 2; prediction j means context classes[j]
  MlpOutput output = MlpOutput::Softmax;
};

// Immutable once built: several threads may classify with one classifier at once (the
// adaptive planners sharing a model do).
class APPLD_API ContextClassifier {
 public:
  // Throws appld::Error naming what is inconsistent (layer shapes, class count versus
  // output width and activation, non-finite weights, a scale <= 0).
  explicit ContextClassifier(MlpWeights weights);

  int features() const { return static_cast<int>(w_.scaler_mean.size()); }
  const MlpWeights& weights() const { return w_; }

  // The output layer's logits for one feature row of features() values; the reference
  // is valid until this thread's next call.
  const std::vector<double>& logits(const double* x) const;
  // The context of one feature row (an entry of weights().classes).
  int predict(const double* x) const;

 private:
  MlpWeights w_;
};

}  // namespace appld
