#include "uavsim/bench/train_bench.h"

#include <vector>

#include "statistics.h"
#include "uavsim/learning/classifier.h"
#include "uavsim/world/random.h"

namespace uavsim::bench {

TrainBenchResult RunTrainBench(const TrainBenchOptions& options) {
  learning::TrainingOptions training;
  training.model = options.model;
  training.input_size = learning::DefaultInputSize(options.model);
  training.threads = options.threads;
  training.epochs = 1;

  learning::ImageSet set;
  set.size = training.input_size;
  world::Rng rng(1, 0);
  const size_t image_bytes = 3 * static_cast<size_t>(set.size) * set.size;
  for (int i = 0; i < options.samples; ++i) {
    for (size_t b = 0; b < image_bytes; ++b) set.pixels.push_back(static_cast<std::uint8_t>(rng.Below(256)));
    set.labels.push_back(static_cast<std::int64_t>(rng.Below(learning::kClassNames.size())));
  }

  TrainBenchResult r;
  r.model = options.model;
  r.input_size = training.input_size;
  r.threads = options.threads;
  r.samples = options.samples;
  r.repeats = options.repeats;
  learning::TrainClassifier(set, {}, training);  // untimed: first-use allocations and kernel choices
  std::vector<double> ours, bare;
  for (int k = 0; k < options.repeats; ++k) {
    const learning::TrainResult t = learning::TrainClassifier(set, {}, training);
    ours.push_back(static_cast<double>(t.samples_seen) / t.train_s);
    bare.push_back(learning::BareTrainingSamplesPerSecond(training, options.samples));
  }
  r.samples_per_s = Median(ours);
  r.bare_samples_per_s = Median(bare);
  r.ratio = r.samples_per_s / r.bare_samples_per_s;
  return r;
}

}  // namespace uavsim::bench
