// Tower classifiers (docs/learning.md, "What is trained"): a 3-class image classifier trained on
// one tower's frames and judged on the common held-out set. libtorch stays inside this module; the
// interface speaks plain buffers, so only the module's own translation units pay for torch's
// headers.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace uavsim::learning {

/// libtorch's half of this library, a module loaded at the first call that reads images or trains
/// (docs/learning.md, "libtorch on demand"), cannot be loaded: a fault of the installation, not of
/// the input. ReadImageFolder, TrainClassifier and BareTrainingSamplesPerSecond throw it.
class TorchModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Class indices as torchvision's ImageFolder gives them (folder names sorted), so a model trained
/// here and one trained in Python on the same folders agree on what index 1 means.
inline constexpr std::array<std::string_view, 3> kClassNames = {"default", "fire", "smoke"};

/// Labelled images, all of one square size: `pixels` is N x 3 x size x size, 8 bits, channel-major
/// per image (the layout the network reads).
struct ImageSet {
  int size = 0;
  std::vector<std::uint8_t> pixels;
  std::vector<std::int64_t> labels;  ///< indices into kClassNames
  std::vector<std::string> files;    ///< where each image came from (relative to the root), if read

  std::int64_t count() const { return static_cast<std::int64_t>(labels.size()); }
  std::array<int, 3> per_class() const;
  /// Appends the images of `other`, which must be of the same size.
  void Append(const ImageSet& other);
};

/// Reads an ImageFolder tree, `root/<class>/<name>.png` for the classes of kClassNames (a class
/// without a folder has no frames), files in name order, each image resampled to `size` x `size`
/// with an antialiased bilinear filter (what torchvision's Resize does). Throws std::runtime_error
/// naming the file on an unreadable PNG and the folder on an unknown class folder.
ImageSet ReadImageFolder(const std::filesystem::path& root, int size);

/// The architectures: `cnn` (small, the CPU default), `resnet18`, `resnet50` and `vgg16` as
/// published, their channel counts scaled by `width` (1 = the published network).
std::vector<std::string> ModelNames();

struct TrainingOptions {
  std::string model = "cnn";
  double width = 1.0;   ///< channel multiplier, > 0
  int input_size = 96;  ///< images are resampled to input_size x input_size
  // The paper's hyper-parameters (Table "Specification of training hyper-parameters"): Adam,
  // cross-entropy over a softmax, batch 77, 20 epochs, 3 classes. The paper gives no learning
  // rate; 3e-3 falling along a cosine beat Adam's published 1e-3, constant, by 0.4 to 5 points on
  // all delivered frames of two paper runs (docs/learning.md).
  int epochs = 20;
  int batch = 77;
  double lr = 3e-3;  ///< Adam's step size at the first batch
  /// "cosine": the step size falls along a half cosine from lr to 0 over the training;
  /// "constant": lr throughout.
  std::string lr_schedule = "cosine";
  int threads = 2;  ///< CPU threads of the tensor library; the same count gives the same numbers
  std::uint64_t seed = 1;  ///< weights, batch order and augmentation
  /// Random flips and quarter turns of the training images: a nadir view has no up, so these are
  /// views the camera could have taken.
  bool augment = true;
};

/// Adam's step size for batch `step` (0-based) of `steps` under options.lr and options.lr_schedule.
/// Throws std::invalid_argument on a schedule other than cosine and constant.
double StepSize(const TrainingOptions& options, std::int64_t step, std::int64_t steps);

/// The default input size of a model: the small CNN reads 96 x 96, the published networks 224.
int DefaultInputSize(const std::string& model);

struct EpochStats {
  double loss = 0.0;      ///< mean cross-entropy over the epoch's training samples
  double accuracy = 0.0;  ///< fraction of the epoch's training samples classified right
};

/// Test frames by true class (rows) and predicted class (columns), in kClassNames order.
using Confusion = std::array<std::array<int, 3>, 3>;

struct TrainResult {
  std::vector<EpochStats> epochs;
  double test_accuracy = 0.0;
  double test_loss = 0.0;
  Confusion test_confusion{};
  double train_s = 0.0;  ///< wall time of the epochs (not the evaluation)
  std::int64_t samples_seen = 0;
};

/// Called after every batch: epoch (0-based), samples done in the epoch, running stats.
using BatchProgress = std::function<void(int epoch, std::int64_t done, std::int64_t total, const EpochStats& running)>;

/// Trains a fresh model of `options.model` on `train` and evaluates it on `test`. Throws
/// std::invalid_argument on an unknown model, bad options, an empty training set or images of
/// another size than options.input_size.
TrainResult TrainClassifier(const ImageSet& train, const ImageSet& test, const TrainingOptions& options,
                            const BatchProgress& progress = {});

/// The baseline of `uavsim bench train`: training samples per second of a bare libtorch loop on
/// the same network, options and batch size (random inputs already normalised; no shuffling,
/// augmentation or statistics), over `samples` samples.
double BareTrainingSamplesPerSecond(const TrainingOptions& options, std::int64_t samples);

}  // namespace uavsim::learning
