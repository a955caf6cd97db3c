// The tower classifier on images whose classes are known by construction: it learns them, gives
// the same numbers twice, reads ImageFolder trees, and every published architecture runs.
#include "uavsim/learning/classifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "support/files.h"
#include "uavsim/render/image.h"
#include "uavsim/world/random.h"

namespace uavsim::learning {
namespace {

constexpr int kSize = 16;  // [px] small enough to train in a second, large enough for 4 pools

// A synthetic scene per class: green noisy ground; `fire` adds a bright orange blob, `smoke` a
// large grey veil, each at a random place. A model that learns nothing scores about 1/3.
ImageSet Synthetic(int per_class, std::uint64_t seed, int size = kSize) {
  world::Rng rng(seed, 0);
  ImageSet set;
  set.size = size;
  for (int label = 0; label < 3; ++label) {
    for (int n = 0; n < per_class; ++n) {
      const double cx = rng.Uniform() * size, cy = rng.Uniform() * size;
      const double radius = label == 1 ? 2.5 : 6.0;
      for (int c = 0; c < 3; ++c) {
        for (int y = 0; y < size; ++y) {
          for (int x = 0; x < size; ++x) {
            double v = (c == 1 ? 110.0 : 70.0) + 40.0 * rng.Uniform();
            const bool inside = (x - cx) * (x - cx) + (y - cy) * (y - cy) < radius * radius;
            if (inside && label == 1) v = c == 0 ? 250.0 : c == 1 ? 140.0 : 30.0;
            if (inside && label == 2) v = 0.4 * v + 0.6 * 200.0;
            set.pixels.push_back(static_cast<std::uint8_t>(v));
          }
        }
      }
      set.labels.push_back(label);
    }
  }
  return set;
}

TrainingOptions Small() {
  TrainingOptions o;
  o.input_size = kSize;
  o.width = 0.5;
  o.epochs = 12;
  o.batch = 16;
  o.threads = 1;
  return o;
}

TEST(ClassifierTest, LearnsASyntheticSetWellAboveChance) {
  const ImageSet train = Synthetic(40, 1), test = Synthetic(30, 2);
  const TrainResult r = TrainClassifier(train, test, Small());
  ASSERT_EQ(r.epochs.size(), 12u);
  EXPECT_LT(r.epochs.back().loss, r.epochs.front().loss);
  // Chance is 1/3; the classes differ by colour at a glance, so 0.8 leaves margin for the tiny model.
  EXPECT_GT(r.test_accuracy, 0.8);
  EXPECT_EQ(r.samples_seen, 12 * train.count());
  // The confusion counts every test frame once, under its true class, and its diagonal is the
  // accuracy.
  int total = 0, right = 0;
  for (int t = 0; t < 3; ++t) {
    int row = 0;
    for (int p = 0; p < 3; ++p) row += r.test_confusion[t][p];
    EXPECT_EQ(row, 30) << "class " << t;
    total += row;
    right += r.test_confusion[t][t];
  }
  EXPECT_DOUBLE_EQ(static_cast<double>(right) / total, r.test_accuracy);
}

TEST(ClassifierTest, SameSeedAndThreadsGiveTheSameNumbers) {
  const ImageSet train = Synthetic(20, 3), test = Synthetic(10, 4);
  TrainingOptions o = Small();
  o.epochs = 3;
  const TrainResult a = TrainClassifier(train, test, o), b = TrainClassifier(train, test, o);
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  for (size_t e = 0; e < a.epochs.size(); ++e) {
    EXPECT_EQ(a.epochs[e].loss, b.epochs[e].loss) << "epoch " << e;
    EXPECT_EQ(a.epochs[e].accuracy, b.epochs[e].accuracy) << "epoch " << e;
  }
  EXPECT_EQ(a.test_loss, b.test_loss);
  o.seed = 2;  // and the seed matters
  EXPECT_NE(TrainClassifier(train, test, o).epochs.front().loss, a.epochs.front().loss);
  o.seed = 1;  // and so does the schedule: it changes the step size from the second batch on
  o.lr_schedule = "constant";
  EXPECT_NE(TrainClassifier(train, test, o).epochs.back().loss, a.epochs.back().loss);
}

/// Whether a file whose path holds `name` is mapped into this process.
bool Mapped(const std::string& name) { return testing::ReadFile("/proc/self/maps").find(name) != std::string::npos; }

// libtorch is the module's, loaded by the first call that trains (docs/learning.md, "libtorch on
// demand"); what needs no tensor library runs without it, and bad input is told without it.
TEST(ClassifierTest, LibtorchIsLoadedByTheFirstTrainingAndNotBefore) {
  // Only the module loaded says an earlier test of this process trained: libtorch mapped without
  // it is libtorch linked into the program, which fails below.
  if (Mapped("libuavsim_learning_torch.so")) GTEST_SKIP() << "an earlier test of this process has trained";
  EXPECT_EQ(ModelNames().size(), 4u);
  EXPECT_EQ(DefaultInputSize("resnet50"), 224);
  EXPECT_EQ(StepSize(Small(), 0, 10), Small().lr);
  TrainingOptions o = Small();
  o.epochs = 1;
  EXPECT_THROW(TrainClassifier(ImageSet{}, ImageSet{}, o), std::invalid_argument);  // told before loading
  EXPECT_THROW(ReadImageFolder("/nonexistent", 16), std::runtime_error);
  EXPECT_FALSE(Mapped("libtorch_cpu"));
  EXPECT_FALSE(Mapped("libuavsim_learning_torch.so"));
  const TrainResult r = TrainClassifier(Synthetic(2, 7), ImageSet{}, o);
  EXPECT_EQ(r.epochs.size(), 1u);
  EXPECT_TRUE(Mapped("libuavsim_learning_torch.so"));
  EXPECT_TRUE(Mapped("libtorch_cpu"));
}

TEST(ClassifierTest, TheCosineScheduleFallsFromTheRateToZero) {
  TrainingOptions o;
  o.lr = 0.004;
  EXPECT_DOUBLE_EQ(StepSize(o, 0, 100), 0.004);
  EXPECT_NEAR(StepSize(o, 50, 100), 0.002, 1e-15);  // cos(pi / 2) = 0, up to rounding of pi
  EXPECT_NEAR(StepSize(o, 99, 100), 0.002 * (1.0 + std::cos(0.99 * std::numbers::pi)), 1e-15);
  EXPECT_LT(StepSize(o, 99, 100), 0.001 * o.lr);  // the last batch steps at 0.025 % of the rate
  o.lr_schedule = "constant";
  EXPECT_EQ(StepSize(o, 99, 100), 0.004);
  o.lr_schedule = "linear";
  EXPECT_THROW(StepSize(o, 0, 100), std::invalid_argument);
}

TEST(ClassifierTest, RejectsBadInput) {
  const ImageSet train = Synthetic(2, 5);
  TrainingOptions o = Small();
  EXPECT_THROW(TrainClassifier(ImageSet{}, train, o), std::invalid_argument);
  o.model = "alexnet";
  try {
    TrainClassifier(train, train, o);
    FAIL() << "an unknown model trained";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: cnn, resnet18, resnet50, vgg16"), std::string::npos) << e.what();
  }
  o = Small();
  o.input_size = 32;  // the images are 16 px
  EXPECT_THROW(TrainClassifier(train, train, o), std::invalid_argument);
  o = Small();
  o.model = "vgg16";  // five 2 x 2 pools: 16 px is too small, said in words rather than torch's trace
  try {
    TrainClassifier(train, train, o);
    FAIL() << "vgg16 read 16 px images";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vgg16 cannot read 16 x 16 images"), std::string::npos) << e.what();
  }
}

TEST(ClassifierTest, EveryArchitectureTrainsAStep) {
  const ImageSet set = Synthetic(2, 6, 32);  // VGG and ResNet halve the input five times
  for (const std::string& model : ModelNames()) {
    TrainingOptions o = Small();
    o.input_size = 32;
    o.model = model;
    o.width = 1.0 / 16;  // the published widths are too slow for a unit test
    o.epochs = 2;
    o.augment = false;  // both epochs see the same six images, in one batch
    o.lr = 1e-4;        // a step small enough to go down the gradient
    const TrainResult r = TrainClassifier(set, set, o);
    ASSERT_EQ(r.epochs.size(), 2u) << model;
    // A fresh three-way head is nearly uninformed: its loss starts near ln 3 = 1.10 (measured
    // 1.03 to 1.25); a head of two classes would start near ln 2 = 0.69, one of ten near 2.3.
    EXPECT_GT(r.epochs[0].loss, 0.8) << model;
    EXPECT_LT(r.epochs[0].loss, 1.4) << model;
    // One small Adam step on a batch lowers that batch's loss (measured: by 0.006 to 0.28): a model
    // whose weights the optimiser does not reach fails. VGG's dropout draws new masks for every
    // batch, so its two losses are of different networks and not compared.
    if (model != "vgg16") {
      EXPECT_LT(r.epochs[1].loss, r.epochs[0].loss) << model;
    }
    // The test accuracy is the share of the six test images on the confusion's diagonal.
    int total = 0, right = 0;
    for (int t = 0; t < 3; ++t) {
      for (int p = 0; p < 3; ++p) total += r.test_confusion[t][p];
      right += r.test_confusion[t][t];
    }
    EXPECT_EQ(total, 6) << model;
    EXPECT_DOUBLE_EQ(r.test_accuracy, right / 6.0) << model;
  }
}

TEST(ClassifierTest, ReadsAnImageFolderInItsClassOrderAndResamples) {
  const testing::ScratchDir dir("image_folder");
  render::RgbImage red{32, 32, std::vector<std::uint8_t>(32 * 32 * 3, 0)};
  for (size_t i = 0; i < red.rgb.size(); i += 3) red.rgb[i] = 200;
  std::filesystem::create_directories(dir / "smoke");
  std::filesystem::create_directories(dir / "default");
  render::WritePng(dir / "smoke" / "b.png", red);
  render::WritePng(dir / "smoke" / "a.png", red);
  render::WritePng(dir / "default" / "z.png", red);
  const ImageSet set = ReadImageFolder(dir.path(), 8);
  ASSERT_EQ(set.count(), 3);
  EXPECT_EQ(set.labels, (std::vector<std::int64_t>{0, 2, 2}));  // default = 0, smoke = 2 (ImageFolder's order)
  EXPECT_EQ(set.files[1], "smoke/a.png");
  EXPECT_EQ(set.per_class(), (std::array<int, 3>{1, 0, 2}));
  ASSERT_EQ(set.pixels.size(), 3u * 3 * 8 * 8);
  EXPECT_EQ(set.pixels[0], 200);         // red plane of the first image, resampled
  EXPECT_EQ(set.pixels[8 * 8], 0);       // its green plane

  std::filesystem::create_directories(dir / "flames");
  try {
    ReadImageFolder(dir.path(), 8);
    FAIL() << "an unknown class folder was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("flames: unknown class folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavsim::learning
