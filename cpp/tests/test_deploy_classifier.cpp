#include <gtest/gtest.h>

#include <vector>

#include "appld/deploy/context_classifier.hpp"

namespace {

// 2 features -> 2 ReLU units -> 3 logits. For x = (3, 6): a = ((3-1)/2, (6-2)/4) = (1, 1);
// hidden = relu((1*1 + 1*2, 1*-1 + 1*1) + (0.5, -1)) = (3.5, 0);
// z = (3.5, 0, -3.5) + bias.
appld::MlpWeights softmaxNet(double bias1) {
  appld::MlpWeights w;
  w.scaler_mean = {1.0, 2.0};
  w.scaler_scale = {2.0, 4.0};
  w.layers.push_back({2, 2, {1.0, -1.0, 2.0, 1.0}, {0.5, -1.0}});
  w.layers.push_back({2, 3, {1.0, 0.0, -1.0, 0.0, 1.0, 1.0}, {0.0, bias1, 0.0}});
  w.classes = {2, 0, 1};
  w.output = appld::MlpOutput::Softmax;
  return w;
}

}  // namespace

TEST(DeployClassifier, SoftmaxKnownAnswer) {
  const appld::ContextClassifier c(softmaxNet(4.0));
  const double x[2] = {3.0, 6.0};
  const std::vector<double> z = c.logits(x);
  ASSERT_EQ(z.size(), 3u);
  EXPECT_DOUBLE_EQ(z[0], 3.5);
  EXPECT_DOUBLE_EQ(z[1], 4.0);
  EXPECT_DOUBLE_EQ(z[2], -3.5);
  EXPECT_EQ(c.predict(x), 0);  // argmax 1 -> classes[1] = 0
  // ReLU: x = (1, 2) standardises to (0, 0): hidden = relu(0.5, -1) = (0.5, 0), z = (0.5, 4, -0.5).
  const double x0[2] = {1.0, 2.0};
  EXPECT_DOUBLE_EQ(c.logits(x0)[0], 0.5);
  EXPECT_DOUBLE_EQ(c.logits(x0)[2], -0.5);
}

TEST(DeployClassifier, SoftmaxTieTakesTheFirstMaximum) {
  const appld::ContextClassifier c(softmaxNet(3.5));
  const double x[2] = {3.0, 6.0};
  EXPECT_EQ(c.predict(x), 2);  // z = (3.5, 3.5, -3.5): index 0 -> classes[0] = 2
}

TEST(DeployClassifier, LogisticDecidesOnTheSignOfTheLogit) {
  appld::MlpWeights w = softmaxNet(0.0);
  w.classes = {4, 7};
  w.output = appld::MlpOutput::Logistic;
  w.layers[1] = {2, 1, {1.0, -1.0}, {-3.5}};
  const double x[2] = {3.0, 6.0};
  EXPECT_EQ(appld::ContextClassifier(w).predict(x), 4);  // z = 0 exactly: not > 0
  w.layers[1].bias = {-3.4};
  EXPECT_EQ(appld::ContextClassifier(w).predict(x), 7);
}

TEST(DeployClassifier, InconsistentWeightsAreErrors) {
  appld::MlpWeights w = softmaxNet(0.0);
  w.layers[1].inputs = 3;
  EXPECT_THROW(appld::ContextClassifier{w}, appld::Error);
  w = softmaxNet(0.0);
  w.scaler_scale[1] = 0.0;
  EXPECT_THROW(appld::ContextClassifier{w}, appld::Error);
  w = softmaxNet(0.0);
  w.output = appld::MlpOutput::Logistic;  // three classes need softmax
  EXPECT_THROW(appld::ContextClassifier{w}, appld::Error);
  w = softmaxNet(0.0);
  w.classes = {0, 1};  // two classes but three outputs
  EXPECT_THROW(appld::ContextClassifier{w}, appld::Error);
}
