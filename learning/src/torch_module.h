// The libtorch half of uavsim::learning, a module of its own (libuavsim_learning_torch.so, built
// from torch_training.cpp and models.cpp) loaded by the first call of classifier.h that trains or
// reads images, so that a program linking uavsim::learning starts without loading libtorch. Its
// relocations cost every process 0.55 s on this project's machine, the whole start-up of
// `uavsim --help` (docs/learning.md, "libtorch on demand").
#pragma once

#include <cstdint>
#include <filesystem>

#include "uavsim/learning/classifier.h"

namespace uavsim::learning {

/// What the module gives, the functions of classifier.h of the same names. Its one exported
/// symbol, kTorchFunctionsSymbol, is a const object of this type.
struct TorchFunctions {
  ImageSet (*read_image_folder)(const std::filesystem::path& root, int size);
  TrainResult (*train_classifier)(const ImageSet& train, const ImageSet& test,
                                  const TrainingOptions& options, const BatchProgress& progress);
  double (*bare_training_samples_per_second)(const TrainingOptions& options, std::int64_t samples);
};

inline constexpr const char* kTorchModuleFile = "libuavsim_learning_torch.so";
inline constexpr const char* kTorchFunctionsSymbol = "uavsim_learning_torch";

/// The module's functions, loaded at the first call from the first of the folders the dynamic
/// loader searches for the program holding this code (its run path first, which
/// learning/CMakeLists.txt sets); later calls return the same. Throws TorchModuleError, with the
/// folders searched or the loader's reason, when the module cannot be loaded.
const TorchFunctions& Torch();

}  // namespace uavsim::learning
