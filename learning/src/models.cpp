#include "models.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "uavsim/learning/classifier.h"

namespace uavsim::learning {
namespace {

namespace nn = torch::nn;

int Scaled(int channels, double width) { return std::max(1, static_cast<int>(std::lround(channels * width))); }

nn::Conv2d Conv(int in, int out, int kernel, int stride = 1) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2).bias(false));
}

/// The small CPU network. Two strided 3 x 3 convolutions take a frame to a quarter of its side with few
/// channels (so little is spent at high resolution), then two 3 x 3 convolution blocks each with
/// a 2 x 2 max pool, all with batch norm and ReLU; the head reads the global average and the
/// global maximum of the last features, the maximum so that a small fire or plume in one corner
/// is not averaged away. About 100 k weights at width 1; at 64 px it trains about 5 times as fast
/// as four pooled blocks at full resolution, the pools' backward passes at 64 and 32 px being
/// most of their cost on a CPU.
struct SmallCnn : Classifier {
  nn::Sequential features;
  nn::Linear head{nullptr};

  SmallCnn(double width, int classes) {
    struct Block {
      int channels, stride;
      bool pool;
    };
    int in = 3;
    for (const Block& b : {Block{16, 2, false}, Block{32, 2, false}, Block{64, 1, true}, Block{128, 1, true}}) {
      const int out = Scaled(b.channels, width);
      features->push_back(Conv(in, out, 3, b.stride));
      features->push_back(nn::BatchNorm2d(out));
      features->push_back(nn::ReLU(true));
      if (b.pool) features->push_back(nn::MaxPool2d(2));
      in = out;
    }
    register_module("features", features);
    head = register_module("head", nn::Linear(2 * in, classes));
  }
  torch::Tensor forward(torch::Tensor x) override {
    const torch::Tensor f = features->forward(x).flatten(2);
    return head(torch::cat({f.mean(2), std::get<0>(f.max(2))}, 1));
  }
};

/// ResNet's residual blocks (He et al. 2016): the basic block of ResNet-18 and the bottleneck of
/// ResNet-50, with a 1 x 1 projection on the shortcut where the shape changes.
struct ResidualBlockImpl : nn::Module {
  nn::Sequential body;
  nn::Sequential shortcut{nullptr};

  ResidualBlockImpl(int in, int planes, int stride, bool bottleneck, int expansion) {
    const int out = planes * expansion;
    if (bottleneck) {
      body = nn::Sequential(Conv(in, planes, 1), nn::BatchNorm2d(planes), nn::ReLU(true),
                            Conv(planes, planes, 3, stride), nn::BatchNorm2d(planes), nn::ReLU(true),
                            Conv(planes, out, 1), nn::BatchNorm2d(out));
    } else {
      body = nn::Sequential(Conv(in, planes, 3, stride), nn::BatchNorm2d(planes), nn::ReLU(true),
                            Conv(planes, planes, 3), nn::BatchNorm2d(planes));
    }
    register_module("body", body);
    if (stride != 1 || in != out) {
      shortcut = register_module("shortcut", nn::Sequential(Conv(in, out, 1, stride), nn::BatchNorm2d(out)));
    }
  }
  torch::Tensor forward(torch::Tensor x) {
    torch::Tensor skip = shortcut ? shortcut->forward(x) : x;
    return torch::relu(body->forward(x) + skip);
  }
};
TORCH_MODULE(ResidualBlock);

/// ResNet-18 (basic blocks 2-2-2-2) and ResNet-50 (bottlenecks 3-4-6-3), torchvision's layout.
struct ResNet : Classifier {
  nn::Sequential stem;
  nn::Sequential stages;
  nn::Linear head{nullptr};

  ResNet(const std::vector<int>& blocks, bool bottleneck, double width, int classes) {
    const int expansion = bottleneck ? 4 : 1;
    int in = Scaled(64, width);
    stem = register_module("stem", nn::Sequential(Conv(3, in, 7, 2), nn::BatchNorm2d(in), nn::ReLU(true),
                                                  nn::MaxPool2d(nn::MaxPool2dOptions(3).stride(2).padding(1))));
    for (size_t s = 0; s < blocks.size(); ++s) {
      const int planes = Scaled(64 << s, width);
      for (int b = 0; b < blocks[s]; ++b) {
        const int stride = (s > 0 && b == 0) ? 2 : 1;
        stages->push_back(ResidualBlock(in, planes, stride, bottleneck, expansion));
        in = planes * expansion;
      }
    }
    stages->push_back(nn::AdaptiveAvgPool2d(1));
    register_module("stages", stages);
    head = register_module("head", nn::Linear(in, classes));
  }
  torch::Tensor forward(torch::Tensor x) override {
    return head(stages->forward(stem->forward(x)).flatten(1));
  }
};

/// VGG-16 (Simonyan and Zisserman 2015), configuration D as torchvision builds it: thirteen 3 x 3
/// convolutions in five pooled stages, a 7 x 7 average pool and three fully connected layers.
struct Vgg16 : Classifier {
  nn::Sequential features;
  nn::Sequential classifier;

  Vgg16(double width, int classes) {
    constexpr int kPool = 0;
    int in = 3;
    for (int c : {64, 64, kPool, 128, 128, kPool, 256, 256, 256, kPool, 512, 512, 512, kPool, 512, 512, 512, kPool}) {
      if (c == kPool) {
        features->push_back(nn::MaxPool2d(2));
        continue;
      }
      const int out = Scaled(c, width);
      features->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, 3).padding(1)));
      features->push_back(nn::ReLU(true));
      in = out;
    }
    features->push_back(nn::AdaptiveAvgPool2d(7));
    register_module("features", features);
    const int hidden = Scaled(4096, width);
    classifier = register_module(
        "classifier", nn::Sequential(nn::Linear(in * 49, hidden), nn::ReLU(true), nn::Dropout(0.5),
                                     nn::Linear(hidden, hidden), nn::ReLU(true), nn::Dropout(0.5),
                                     nn::Linear(hidden, classes)));
  }
  torch::Tensor forward(torch::Tensor x) override { return classifier->forward(features->forward(x).flatten(1)); }
};

}  // namespace

std::shared_ptr<Classifier> MakeClassifier(const std::string& name, double width, int classes) {
  if (!(width > 0.0) || !std::isfinite(width)) {
    throw std::invalid_argument("model width " + std::to_string(width) + ": expected a number > 0");
  }
  if (name == "cnn") return std::make_shared<SmallCnn>(width, classes);
  if (name == "resnet18") return std::make_shared<ResNet>(std::vector<int>{2, 2, 2, 2}, false, width, classes);
  if (name == "resnet50") return std::make_shared<ResNet>(std::vector<int>{3, 4, 6, 3}, true, width, classes);
  if (name == "vgg16") return std::make_shared<Vgg16>(width, classes);
  std::string allowed;
  for (const std::string& n : ModelNames()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown model '" + name + "'; allowed: " + allowed);
}

}  // namespace uavsim::learning
