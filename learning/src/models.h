// The classifier networks, as libtorch modules. Private to the learning module.
#pragma once

#include <memory>
#include <string>

#include <torch/torch.h>

namespace uavsim::learning {

/// An image classifier: N x 3 x H x W in, N x classes logits out.
struct Classifier : torch::nn::Module {
  virtual torch::Tensor forward(torch::Tensor x) = 0;
};

/// A fresh, initialised network (torch's global generator seeds the weights). Throws
/// std::invalid_argument naming the model and the allowed names if `name` is unknown.
std::shared_ptr<Classifier> MakeClassifier(const std::string& name, double width, int classes);

}  // namespace uavsim::learning
