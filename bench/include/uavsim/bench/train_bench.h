// `uavsim bench train`: training throughput of a tower classifier against a bare libtorch loop on
// the same network in the same process.
#pragma once

#include <string>

namespace uavsim::bench {

struct TrainBenchOptions {
  std::string model = "cnn";
  int samples = 1540;  ///< training samples per timed run (20 batches of 77)
  int repeats = 3;     ///< timed runs of each loop; the figures are medians
  int threads = 2;
};

struct TrainBenchResult {
  std::string model;
  int input_size = 0;
  int threads = 0;
  int samples = 0;
  int repeats = 0;
  double samples_per_s = 0.0;       ///< uavsim's training loop (batching, augmentation, statistics)
  double bare_samples_per_s = 0.0;  ///< bare libtorch forward, backward and step on fixed tensors
  double ratio = 0.0;
};

/// The paper's preset (Adam, batch 77) on images of the model's default input size; random pixels
/// and labels, since the cost of a step does not depend on what the images show.
TrainBenchResult RunTrainBench(const TrainBenchOptions& options);

}  // namespace uavsim::bench
