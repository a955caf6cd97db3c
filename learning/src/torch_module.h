// The libtorch half of uavsim::learning, a module of its own (libuavsim_learning_torch.so, built
// from torch_training.cpp and models.cpp) loaded by the first call of classifier.h that reads
// images or trains, so that a program linking uavsim::learning starts without loading libtorch,
// whose relocations took every process half a second on this project's machine (docs/learning.md,
// "libtorch on demand").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "uavsim/learning/classifier.h"

namespace uavsim::learning {

/// The sizes of what the module's functions take and give, as a translation unit sees them: a
/// module built from other sources than the program (another version or build of uavsim found
/// first) is refused rather than called with types it lays out otherwise.
inline constexpr std::array<std::size_t, 5> kTorchModuleLayout = {
    sizeof(ImageSet), sizeof(TrainingOptions), sizeof(TrainResult), sizeof(EpochStats),
    sizeof(BatchProgress)};

/// What the module gives: its version and layout, first in every build so that any module's can
/// be read, then the functions of classifier.h of the same names, called with input that
/// torch_module.cpp has checked. Its one exported symbol, kTorchFunctionsSymbol, is a const object
/// of this type.
struct TorchFunctions {
  const char* version;                ///< UAVSIM_VERSION of its build
  std::array<std::size_t, 5> layout;  ///< kTorchModuleLayout of its build
  ImageSet (*read_image_folder)(const std::filesystem::path& root, int size);
  TrainResult (*train_classifier)(const ImageSet& train, const ImageSet& test,
                                  const TrainingOptions& options, const BatchProgress& progress);
  double (*bare_training_samples_per_second)(const TrainingOptions& options, std::int64_t samples);
};

inline constexpr const char* kTorchModuleFile = "libuavsim_learning_torch.so";
inline constexpr const char* kTorchFunctionsSymbol = "uavsim_learning_torch";

}  // namespace uavsim::learning
