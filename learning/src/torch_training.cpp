// The libtorch half of uavsim::learning: the functions of classifier.h that run libtorch, built as
// a module of its own that torch_module.cpp loads on the first call (docs/learning.md, "libtorch
// on demand"), after checking their input. It exports one symbol, the table of its functions
// (torch_module.map); everything else stays inside.
#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "models.h"
#include "torch_module.h"
#include "uavsim/learning/classifier.h"
#include "uavsim/render/image.h"
#include "uavsim/world/random.h"

namespace uavsim::learning {
namespace {

namespace fs = std::filesystem;

// Pixels are scaled to about zero mean and unit spread: (x / 255 - 0.5) / 0.25.
constexpr double kPixelMean = 0.5;
constexpr double kPixelSpread = 0.25;
// Evaluation needs no gradients, so it can take larger batches than training.
constexpr std::int64_t kEvalBatch = 256;

torch::Tensor AsTensor(const ImageSet& set) {
  // from_blob does not copy and wants a mutable pointer; the tensor is only read.
  auto* data = const_cast<std::uint8_t*>(set.pixels.data());
  return torch::from_blob(data, {set.count(), 3, set.size, set.size}, torch::kUInt8);
}

torch::Tensor Normalised(const torch::Tensor& pixels) {
  return pixels.to(torch::kFloat32).div_(255.0).sub_(kPixelMean).div_(kPixelSpread);
}

/// Mean loss and accuracy of `model` on `set`, without gradients, in evaluation mode; the
/// confusion counts are added to `confusion`.
EpochStats Evaluate(Classifier& model, const ImageSet& set, Confusion* confusion) {
  if (set.count() == 0) {
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  }
  torch::NoGradGuard no_grad;
  model.eval();
  const torch::Tensor pixels = AsTensor(set);
  const torch::Tensor labels = torch::tensor(set.labels, torch::kInt64);
  double loss_sum = 0.0;
  std::int64_t correct = 0;
  for (std::int64_t from = 0; from < set.count(); from += kEvalBatch) {
    const std::int64_t to = std::min(set.count(), from + kEvalBatch);
    const torch::Tensor logits = model.forward(Normalised(pixels.slice(0, from, to)));
    const torch::Tensor y = labels.slice(0, from, to);
    loss_sum +=
        torch::nn::functional::cross_entropy(
            logits, y, torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum))
            .item<double>();
    const torch::Tensor predicted = logits.argmax(1);
    correct += predicted.eq(y).sum().item<std::int64_t>();
    const auto p = predicted.accessor<std::int64_t, 1>();
    for (std::int64_t i = 0; i < p.size(0); ++i) {
      ++(*confusion)[static_cast<size_t>(set.labels[static_cast<size_t>(from + i)])]
                    [static_cast<size_t>(p[i])];
    }
  }
  const double n = static_cast<double>(set.count());
  return {loss_sum / n, static_cast<double>(correct) / n};
}

/// Each image of the batch flipped and turned at random (one of the eight symmetries of a square).
torch::Tensor Augmented(torch::Tensor batch, world::Rng& rng) {
  for (std::int64_t i = 0; i < batch.size(0); ++i) {
    const std::uint64_t symmetry = rng.Below(8);
    torch::Tensor image = batch[i];
    if (symmetry & 4) image = image.flip({2});
    if (symmetry & 3) image = image.rot90(static_cast<std::int64_t>(symmetry & 3), {1, 2});
    batch[i].copy_(image);
  }
  return batch;
}

ImageSet ReadAndResample(const fs::path& root, int size) {
  ImageSet set;
  set.size = size;
  for (size_t label = 0; label < kClassNames.size(); ++label) {
    const fs::path folder = root / kClassNames[label];
    if (!fs::is_directory(folder)) continue;
    std::vector<fs::path> files;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
      if (entry.is_regular_file() && entry.path().extension() == ".png")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      const render::RgbaImage image = render::ReadPng(file);
      torch::Tensor rgb = torch::from_blob(const_cast<std::uint8_t*>(image.rgba.data()),
                                           {image.height, image.width, 4}, torch::kUInt8)
                              .slice(2, 0, 3)
                              .permute({2, 0, 1})
                              .unsqueeze(0);
      if (image.width != size || image.height != size) {
        rgb = torch::nn::functional::interpolate(rgb.to(torch::kFloat32),
                                                 torch::nn::functional::InterpolateFuncOptions()
                                                     .size(std::vector<std::int64_t>{size, size})
                                                     .mode(torch::kBilinear)
                                                     .align_corners(false)
                                                     .antialias(true))
                  .round_()
                  .clamp_(0, 255)
                  .to(torch::kUInt8);
      }
      rgb = rgb.contiguous();
      const std::uint8_t* p = rgb.data_ptr<std::uint8_t>();
      set.pixels.insert(set.pixels.end(), p, p + 3 * size * size);
      set.labels.push_back(static_cast<std::int64_t>(label));
      set.files.push_back(fs::relative(file, root).string());
    }
  }
  return set;
}

TrainResult Train(const ImageSet& train, const ImageSet& test, const TrainingOptions& options,
                  const BatchProgress& progress) {
  torch::set_num_threads(options.threads);
  torch::manual_seed(options.seed);
  const std::shared_ptr<Classifier> model =
      MakeClassifier(options.model, options.width, kClassNames.size());
  torch::optim::Adam optimiser(model->parameters(), torch::optim::AdamOptions(options.lr));
  world::Rng rng(options.seed, 0);

  const torch::Tensor pixels = AsTensor(train);
  const torch::Tensor labels = torch::tensor(train.labels, torch::kInt64);
  std::vector<std::int64_t> order(static_cast<size_t>(train.count()));
  std::iota(order.begin(), order.end(), 0);

  const std::int64_t batches_per_epoch = (train.count() + options.batch - 1) / options.batch;
  std::int64_t step = 0;

  TrainResult result;
  const auto start = std::chrono::steady_clock::now();
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    model->train();
    for (size_t i = order.size() - 1; i > 0; --i)
      std::swap(order[i], order[rng.Below(i + 1)]);  // Fisher-Yates
    double loss_sum = 0.0;
    std::int64_t correct = 0, done = 0;
    for (std::int64_t from = 0; from < train.count(); from += options.batch) {
      const std::int64_t to = std::min(train.count(), from + options.batch);
      const torch::Tensor index =
          torch::tensor(std::vector<std::int64_t>(order.begin() + from, order.begin() + to));
      torch::Tensor x = Normalised(pixels.index_select(0, index));
      if (options.augment) x = Augmented(x, rng);
      const torch::Tensor y = labels.index_select(0, index);
      // libtorch's Adam reads its step size from the parameter group's options at every step.
      static_cast<torch::optim::AdamOptions&>(optimiser.param_groups()[0].options())
          .lr(StepSize(options, step++, batches_per_epoch * options.epochs));
      const torch::Tensor logits = model->forward(x);
      const torch::Tensor loss = torch::nn::functional::cross_entropy(logits, y);
      optimiser.zero_grad();
      loss.backward();
      optimiser.step();
      loss_sum += loss.item<double>() * static_cast<double>(to - from);
      correct += logits.argmax(1).eq(y).sum().item<std::int64_t>();
      done = to;
      if (progress) {
        progress(epoch, done, train.count(),
                 {loss_sum / static_cast<double>(done),
                  static_cast<double>(correct) / static_cast<double>(done)});
      }
    }
    result.epochs.push_back({loss_sum / static_cast<double>(done),
                             static_cast<double>(correct) / static_cast<double>(done)});
    result.samples_seen += done;
  }
  result.train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const EpochStats judged = Evaluate(*model, test, &result.test_confusion);
  result.test_loss = judged.loss;
  result.test_accuracy = judged.accuracy;
  return result;
}

TrainResult TrainOrExplain(const ImageSet& train, const ImageSet& test,
                           const TrainingOptions& options, const BatchProgress& progress) {
  try {
    return Train(train, test, options, progress);
  } catch (const c10::Error& e) {
    // Torch's message carries a stack trace; its first line says what went wrong.
    const std::string what = e.what();
    throw std::invalid_argument(
        options.model + " cannot read " + std::to_string(options.input_size) + " x " +
        std::to_string(options.input_size) + " images: " + what.substr(0, what.find('\n')));
  }
}

double BareLoopSamplesPerSecond(const TrainingOptions& options, std::int64_t samples) {
  torch::set_num_threads(options.threads);
  torch::manual_seed(options.seed);
  const std::shared_ptr<Classifier> model =
      MakeClassifier(options.model, options.width, kClassNames.size());
  torch::optim::Adam optimiser(model->parameters(), torch::optim::AdamOptions(options.lr));
  model->train();
  const torch::Tensor x = torch::randn({options.batch, 3, options.input_size, options.input_size});
  const torch::Tensor y =
      torch::randint(static_cast<std::int64_t>(kClassNames.size()), {options.batch}, torch::kInt64);
  const std::int64_t batches = std::max<std::int64_t>(1, samples / options.batch);
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t b = 0; b < batches; ++b) {
    const torch::Tensor loss = torch::nn::functional::cross_entropy(model->forward(x), y);
    optimiser.zero_grad();
    loss.backward();
    optimiser.step();
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return static_cast<double>(batches * options.batch) / wall_s;
}

}  // namespace
}  // namespace uavsim::learning

extern "C" __attribute__((visibility("default")))
const uavsim::learning::TorchFunctions uavsim_learning_torch = {
    .version = UAVSIM_VERSION,
    .layout = uavsim::learning::kTorchModuleLayout,
    .read_image_folder = uavsim::learning::ReadAndResample,
    .train_classifier = uavsim::learning::TrainOrExplain,
    .bare_training_samples_per_second = uavsim::learning::BareLoopSamplesPerSecond,
};
