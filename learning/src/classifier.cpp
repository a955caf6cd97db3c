// What both halves of the learning library use and needs no libtorch: image sets, the model names
// and input sizes, the step-size schedule. The functions that train are in torch_module.cpp, which
// hands them to the libtorch module.
#include "uavsim/learning/classifier.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace uavsim::learning {

std::array<int, 3> ImageSet::per_class() const {
  std::array<int, 3> n{};
  for (std::int64_t label : labels) ++n[static_cast<size_t>(label)];
  return n;
}

void ImageSet::Append(const ImageSet& other) {
  if (other.count() == 0) return;
  if (count() > 0 && other.size != size) {
    throw std::invalid_argument("cannot join images of " + std::to_string(other.size) + " px to " + std::to_string(size) + " px");
  }
  size = other.size;
  pixels.insert(pixels.end(), other.pixels.begin(), other.pixels.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
  files.insert(files.end(), other.files.begin(), other.files.end());
}

std::vector<std::string> ModelNames() { return {"cnn", "resnet18", "resnet50", "vgg16"}; }

// 96 px for the small CNN: on all delivered frames of a paper run it reached 82 % at 64 px, 86 % at
// 96 and 89 % at 128, at 2.2 and 4 times 64 px's cost; 96 keeps `uavsim compare` within minutes.
int DefaultInputSize(const std::string& model) { return model == "cnn" ? 96 : 224; }

// Loshchilov and Hutter's cosine schedule, without restarts: large steps while the weights are far
// from a minimum, small ones in the last epochs. On all delivered frames of two paper runs, 3e-3
// with it scored 87.7 to 89.8 % (five trainings), 3e-3 held constant 83.6 to 88.3 %, Adam's 1e-3
// held constant 84.8 and 87.7 % (docs/learning.md).
double StepSize(const TrainingOptions& options, std::int64_t step, std::int64_t steps) {
  if (options.lr_schedule == "constant") return options.lr;
  if (options.lr_schedule == "cosine") {
    return 0.5 * options.lr * (1.0 + std::cos(std::numbers::pi * static_cast<double>(step) / static_cast<double>(steps)));
  }
  throw std::invalid_argument("learning-rate schedule '" + options.lr_schedule + "'; allowed: cosine, constant");
}

}  // namespace uavsim::learning
