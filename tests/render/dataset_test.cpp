// The dataset writer on the authored assets: ImageFolder layout, a manifest that agrees with the
// files, byte-identical rewrites, fire frames labelled fire, a burning region's fires drawn anew
// each epoch, other UAVs in the frames where the fleet's track has them, and csv rows read back
// or refused. Labels against docs/rendering.md's thresholds on frames whose fire and smoke pixels
// are known from their construction: patches of known size in a rendered frame, and a scripted
// backend's segmentations through the writer.
#include "uavsim/render/dataset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "render/tiny_assets.h"
#include "support/files.h"
#include "support/png_grey16.h"

namespace uavsim::render {
namespace {

namespace fs = std::filesystem;
using records::Capture;
using records::FleetTrack;
using world::RegionState;

DatasetRequest Request(const fs::path& out) {
  DatasetRequest r;
  r.map = {375.0, 3};
  r.towers = {{{187.5, 187.5}, 30.0}};
  const std::vector<RegionState> e0 = {RegionState::kDefault, RegionState::kFire,    RegionState::kSmoke,
                                       RegionState::kDefault, RegionState::kDefault, RegionState::kFire,
                                       RegionState::kSmoke,   RegionState::kDefault, RegionState::kDefault};
  std::vector<RegionState> e1 = e0;
  e1[0] = RegionState::kFire;
  r.region_history = {e0, e1};
  r.epoch_s = 100.0;
  // content, uav, region, state, t_s, frames, p_W, q_WB, tower
  auto C = [&](int id, int region, double t_s, int tower) {
    const Eigen::Vector2d c = r.map.RegionCentre(region);
    const int epoch = t_s < 100.0 ? 0 : 1;
    return Capture{id, id % 2, region, r.region_history[epoch][region], t_s, 2,
                   Eigen::Vector3d(c.x(), c.y(), 50.0), Eigen::Quaterniond::Identity(), tower};
  };
  r.captures = {C(5, 1, 10.0, 0), C(1, 0, 20.0, -1), C(2, 2, 30.0, 0),
                C(3, 0, 150.0, 1), C(4, 4, 160.0, -1), C(0, 5, 40.0, 1)};
  r.cameras[0].width = 64;
  r.cameras[0].height = 64;
  r.seed = 7;
  r.test_frames_per_class = 3;
  r.out_dir = out;
  return r;
}

std::string Slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Every regular file under `dir`, by path relative to it, with its bytes.
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).generic_string()] = Slurp(e.path());
  }
  return out;
}

std::string Field(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = line.find(k);
  if (at == std::string::npos) return {};
  size_t b = at + k.size(), e = b;
  if (line[b] == '"') {
    e = line.find('"', b + 1);
    return line.substr(b + 1, e - b - 1);
  }
  while (e < line.size() && line[e] != ',' && line[e] != '}') ++e;
  return line.substr(b, e - b);
}

class DatasetTest : public ::testing::Test {
 protected:
  DatasetTest()
      : scratch_(std::string("dataset_") +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name()),
        root_(scratch_.path()),
        library_(UAVSIM_ASSETS_DIR),
        builder_(library_),
        backend_(library_) {}
  uavsim::testing::ScratchDir scratch_;
  const fs::path root_;
  AssetLibrary library_;
  SceneBuilder builder_;
  OsMesaBackend backend_;
};

TEST_F(DatasetTest, LayoutAndManifestAgree) {
  const DatasetRequest r = Request(root_ / "a");
  const auto t0 = std::chrono::steady_clock::now();
  const DatasetSummary s = WriteDataset(r, backend_, builder_);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("dataset: %d content frames in %.3f s (%.1f frames/s at %dx%d); %d test renders; total %.3f s\n",
              s.frames, s.render_s, s.frames / s.render_s, r.cameras[0].width, r.cameras[0].height,
              s.test_renders, wall);
  EXPECT_EQ(s.frames, 12);
  EXPECT_EQ(s.per_class[0] + s.per_class[1] + s.per_class[2], 12);
  EXPECT_EQ(s.test_frames, 9);
  const fs::path d = r.out_dir / "dataset";
  EXPECT_FALSE(fs::exists(r.out_dir / "dataset.partial"));
  // ImageFolder: every top folder holds only class folders, which hold only PNGs.
  std::set<std::string> tops;
  for (const auto& top : fs::directory_iterator(d)) {
    if (!top.is_directory()) {
      EXPECT_EQ(top.path().filename(), "manifest.jsonl");
      continue;
    }
    tops.insert(top.path().filename().string());
    for (const auto& cls : fs::directory_iterator(top.path())) {
      ASSERT_TRUE(cls.is_directory()) << cls.path();
      const std::string name = cls.path().filename().string();
      EXPECT_TRUE(name == "default" || name == "fire" || name == "smoke") << cls.path();
      for (const auto& f : fs::directory_iterator(cls.path())) {
        EXPECT_TRUE(f.is_regular_file());
        EXPECT_EQ(f.path().extension(), ".png") << f.path();
      }
    }
  }
  EXPECT_EQ(tops, (std::set<std::string>{"test", "tower_0", "tower_1", "undelivered"}));
  for (const char* cls : {"default", "fire", "smoke"}) {
    const auto n = std::distance(fs::directory_iterator(d / "test" / cls), fs::directory_iterator());
    EXPECT_EQ(n, 3) << cls;
  }
  // One manifest line a file, naming it, its class folder and its tower.
  auto files = Files(d);
  files.erase("manifest.jsonl");
  std::istringstream manifest(Slurp(d / "manifest.jsonl"));
  std::string line;
  std::set<std::string> listed;
  std::array<int, 3> per_class{};
  while (std::getline(manifest, line)) {
    const std::string file = Field(line, "file"), cls = Field(line, "class");
    ASSERT_TRUE(files.count(file)) << file;
    EXPECT_TRUE(listed.insert(file).second) << file;
    const std::string top = file.substr(0, file.find('/'));
    EXPECT_EQ(file.substr(top.size() + 1, cls.size() + 1), cls + "/") << file;
    const int tower = std::stoi(Field(line, "tower"));
    if (top != "test") {
      EXPECT_EQ(top, tower >= 0 ? "tower_" + std::to_string(tower) : "undelivered");
      for (int k = 0; k < 3; ++k) per_class[k] += cls == world::RegionStateName(static_cast<RegionState>(k));
    }
    EXPECT_EQ(Field(line, "width"), "64");
    EXPECT_NE(Field(line, "fx"), "");
    const long fire = std::stol(Field(line, "fire_pixels")),
               smoke = std::stol(Field(line, "smoke_pixels"));
    EXPECT_EQ(Field(line, "fire_box") == "null", fire == 0) << line;
    EXPECT_EQ(Field(line, "smoke_box") == "null", smoke == 0) << line;
    // docs/rendering.md's rule on 64 x 64 = 4096 pixels: fire from 0.2 % (8.2, so 9 pixels), else
    // smoke from 2 % (81.9, so 82), else default; a test frame is clear: no fire pixel unless fire,
    // and a default one under 0.5 % smoke (20.5, so at most 20).
    EXPECT_EQ(cls, fire >= 9 ? "fire" : smoke >= 82 ? "smoke" : "default") << line;
    if (top == "test" && cls != "fire") {
      EXPECT_EQ(fire, 0) << line;
      if (cls == "default") {
        EXPECT_LE(smoke, 20) << line;
      }
    }
  }
  EXPECT_EQ(listed.size(), 12u + 9u);  // content frames and test frames
  EXPECT_EQ(listed.size(), files.size());
  EXPECT_EQ(per_class, s.per_class);
}

TEST_F(DatasetTest, TheSameRequestGivesByteIdenticalFiles) {
  DatasetRequest r = Request(root_ / "a");
  r.captures.resize(3);
  r.test_frames_per_class = 1;
  WriteDataset(r, backend_, builder_);
  r.out_dir = root_ / "b";
  WriteDataset(r, backend_, builder_);
  const auto a = Files(root_ / "a" / "dataset"), b = Files(root_ / "b" / "dataset");
  EXPECT_EQ(a.size(), 6u + 3u + 1u);  // 2 + 2 + 2 frames, 3 test, manifest
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
  // And again into the same folder: the old dataset is replaced, not added to.
  r.captures.resize(1);
  WriteDataset(r, backend_, builder_);
  EXPECT_EQ(Files(root_ / "b" / "dataset").size(), 2u + 3u + 1u);  // 2 frames, 3 test, manifest
}

TEST_F(DatasetTest, AFireCaptureOverAFireRegionIsFire) {
  DatasetRequest r = Request(root_ / "a");
  r.captures = {r.captures[0]};  // region 1 burns in epoch 0
  ASSERT_EQ(r.captures[0].state, RegionState::kFire);
  r.test_frames_per_class = 0;
  const DatasetSummary s = WriteDataset(r, backend_, builder_);
  EXPECT_EQ(s.per_class[static_cast<int>(RegionState::kFire)], 2);
  EXPECT_TRUE(fs::exists(r.out_dir / "dataset" / "tower_0" / "fire" / "c5_f0.png"));
  EXPECT_TRUE(fs::exists(r.out_dir / "dataset" / "tower_0" / "fire" / "c5_f1.png"));
}

// Labels against scenes whose pixels are known from their construction: flat patches of a `fire_`
// and a `smoke_` material (docs/rendering.md: a material's class is its name's prefix), seen
// straight down by a 250 x 200 camera whose ground pixel is 0.1 m square, cover exact rectangles
// of pixels, their edges on pixel edges. On 50,000 pixels docs/rendering.md's thresholds are 100
// fire pixels (0.2 %) and 1000 smoke pixels (2 %), each "at least".
TEST(LabelOfTest, FireFromTwoTenthsOfAPercentThenSmokeFromTwoPercent) {
  const testing::TinyAssets assets("dataset_label");
  testing::WriteText(assets.dir() / "models" / "patch.mtl",
                     testing::MtlMaterial("fire_patch", "paint.png", false) +
                         testing::MtlMaterial("smoke_patch", "roof.png", false));
  testing::WriteText(assets.dir() / "models" / "fire_patch.obj",
                     "mtllib patch.mtl\n" + testing::ObjQuad(1.0, 0.0, 1.0, "fire_patch"));
  testing::WriteText(assets.dir() / "models" / "smoke_patch.obj",
                     "mtllib patch.mtl\n" + testing::ObjQuad(1.0, 0.0, 1.0, "smoke_patch"));
  AssetLibrary library(assets.dir());
  OsMesaBackend backend(library);
  // Heading east, nadir: image right is south (-y), image down is west (-x); 500 px of focal
  // length 50 m above the patches puts 0.1 m on a pixel.
  const Eigen::Vector2d centre(62.5, 62.5);
  CameraView view;
  view.spec.width = 250;
  view.spec.height = 200;
  view.spec.vertical_fov_rad = 2.0 * std::atan(100.0 / 500.0);
  view.pose = GimbalCameraPose({centre.x(), centre.y(), 50.05}, Eigen::Quaterniond::Identity(),
                               view.spec.gimbal_pitch_rad);
  // A patch over the pixels [u0, u0 + w) x [v0, v0 + h), 5 cm above the ground.
  const auto patch = [&](const std::string& asset, int u0, int v0, int w, int h) {
    const double x = centre.x() - 0.1 * (v0 + 0.5 * h - 100),
                 y = centre.y() - 0.1 * (u0 + 0.5 * w - 125);
    return PropPlacement{asset, Eigen::Vector3d(x, y, 0.05), 0.0,
                         Eigen::Vector3d(0.1 * h, 0.1 * w, 1.0)};
  };
  struct Case {
    std::vector<PropPlacement> patches;
    long fire, smoke;
    RegionState label;
  };
  const PropPlacement fire_100 = patch("fire_patch", 20, 20, 10, 10),
                      fire_99 = patch("fire_patch", 20, 20, 9, 11);
  const PropPlacement smoke_1000 = patch("smoke_patch", 100, 100, 40, 25),
                      smoke_999 = patch("smoke_patch", 100, 100, 37, 27);
  const std::vector<Case> cases = {
      {{fire_100}, 100, 0, RegionState::kFire},
      {{fire_99}, 99, 0, RegionState::kDefault},
      {{smoke_1000}, 0, 1000, RegionState::kSmoke},
      {{smoke_999}, 0, 999, RegionState::kDefault},
      {{fire_99, smoke_1000}, 99, 1000, RegionState::kSmoke},
      {{fire_100, smoke_1000}, 100, 1000, RegionState::kFire},  // fire first
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SceneSpec scene;
    scene.map = {125.0, 1};
    scene.regions = {{"ground_grass", RegionState::kDefault}};
    scene.props = cases[k].patches;
    backend.SetScene(scene);
    Frame frame;
    backend.Render(SceneSnapshot{}, view, {Channel::kRgb, Channel::kSegmentation}, &frame);
    ASSERT_EQ(frame.segmentation.class_id.size(), 50000u);
    // The construction holds: exactly the patches' pixels are fire and smoke.
    const auto count = [&](SegClass c) {
      return std::count(frame.segmentation.class_id.begin(), frame.segmentation.class_id.end(),
                        static_cast<std::uint8_t>(c));
    };
    ASSERT_EQ(count(SegClass::kFire), cases[k].fire) << "case " << k;
    ASSERT_EQ(count(SegClass::kSmoke), cases[k].smoke) << "case " << k;
    EXPECT_EQ(LabelOf(frame.segmentation), cases[k].label) << "case " << k;
  }
}

/// A backend that draws no scene: each frame's segmentation holds the next fire and smoke pixel
/// counts of its script (fire from the first pixel on, smoke after it, the script repeating), so
/// that a frame's label is known from its construction.
class ScriptedBackend final : public RenderBackend {
 public:
  struct Pixels {
    int fire = 0, smoke = 0;
  };
  explicit ScriptedBackend(std::vector<Pixels> script) : script_(std::move(script)) {}
  void SetScene(const SceneSpec&) override {}
  void Render(const SceneSnapshot&, const CameraView& view, const Channels&,
              Frame* frame) override {
    const Pixels p = script_[calls_++ % script_.size()];
    const int w = view.spec.width, h = view.spec.height;
    frame->rgb =
        RgbImage{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3, 100)};
    frame->depth = DepthImage{};
    frame->segmentation =
        SegmentationImage{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
    std::fill_n(frame->segmentation.class_id.begin(), p.fire,
                static_cast<std::uint8_t>(SegClass::kFire));
    std::fill_n(frame->segmentation.class_id.begin() + p.fire, p.smoke,
                static_cast<std::uint8_t>(SegClass::kSmoke));
    frame->stats = FrameStats{};
  }
  std::string Describe() const override { return "scripted"; }

 private:
  std::vector<Pixels> script_;
  std::size_t calls_ = 0;
};

// The writer files each frame under the label its pixels give, by docs/rendering.md's rule on
// 64 x 64 = 4096 pixels: fire from 0.2 % (8.2, so 9 pixels), else smoke from 2 % (81.9, so 82),
// else default, whatever the region's state; the held-out set keeps clear frames only: no fire
// pixel unless fire, and a default one under 0.5 % smoke (20.5, so at most 20).
TEST(DatasetWriterTest, FilesEachFrameUnderItsPixelsLabel) {
  const testing::TinyAssets assets("dataset_scripted");
  AssetLibrary library(assets.dir());
  const SceneBuilder builder(library);
  // Contents 0 to 5 (one frame each, in content order), then the test set's renders: three
  // frames it must drop, then one clear frame of each class.
  ScriptedBackend backend({
      {9, 0},     // content 0: fire
      {8, 0},     // content 1: default
      {0, 82},    // content 2: smoke
      {0, 81},    // content 3: default
      {8, 82},    // content 4: smoke
      {9, 4000},  // content 5: fire, before smoke
      {1, 0},     // default with a fire pixel: not clear
      {0, 21},    // default with 0.5 % smoke: not clear
      {3, 100},   // smoke with fire pixels: not clear
      {0, 20},    // test frame 0: default
      {0, 82},    // test frame 1: smoke
      {9, 0},     // test frame 2: fire
  });
  DatasetRequest r = Request(assets.dir() / "out");
  r.region_history = {std::vector<RegionState>(9, RegionState::kDefault)};
  r.captures.clear();
  // Each region's recorded state the opposite of what its pixels show: labels are the pixels'.
  const RegionState recorded[] = {RegionState::kDefault, RegionState::kFire, RegionState::kFire,
                                  RegionState::kSmoke,   RegionState::kFire, RegionState::kSmoke};
  for (int id = 0; id < 6; ++id) {
    const Eigen::Vector2d c = r.map.RegionCentre(id);
    r.captures.push_back(Capture{id, 0, id, recorded[id], 10.0 + id, 1,
                                 Eigen::Vector3d(c.x(), c.y(), 50.0),
                                 Eigen::Quaterniond::Identity(), 0});
  }
  r.test_frames_per_class = 1;
  const DatasetSummary s = WriteDataset(r, backend, builder);
  EXPECT_EQ(s.frames, 6);
  EXPECT_EQ(s.per_class, (std::array<int, 3>{2, 2, 2}));  // default, smoke, fire
  EXPECT_EQ(s.test_frames, 3);
  const auto files = Files(r.out_dir / "dataset");
  std::set<std::string> names;
  for (const auto& [name, bytes] : files) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"manifest.jsonl", "tower_0/fire/c0_f0.png",
                                          "tower_0/default/c1_f0.png", "tower_0/smoke/c2_f0.png",
                                          "tower_0/default/c3_f0.png", "tower_0/smoke/c4_f0.png",
                                          "tower_0/fire/c5_f0.png", "test/default/t000000.png",
                                          "test/smoke/t000001.png", "test/fire/t000002.png"}));
  // The test set kept the clear frames, the last three of the script, and dropped the others.
  std::map<std::string, std::pair<long, long>> pixels;
  std::istringstream manifest(files.at("manifest.jsonl"));
  for (std::string line; std::getline(manifest, line);) {
    pixels[Field(line, "file")] = {std::stol(Field(line, "fire_pixels")),
                                   std::stol(Field(line, "smoke_pixels"))};
  }
  EXPECT_EQ(pixels.size(), 9u);
  EXPECT_EQ(pixels["test/default/t000000.png"], (std::pair<long, long>{0, 20}));
  EXPECT_EQ(pixels["test/smoke/t000001.png"], (std::pair<long, long>{0, 82}));
  EXPECT_EQ(pixels["test/fire/t000002.png"], (std::pair<long, long>{9, 0}));
  EXPECT_EQ(pixels["tower_0/smoke/c4_f0.png"], (std::pair<long, long>{8, 82}));
  EXPECT_GE(s.test_renders, 6);
}

/// The fire box [x0, y0, x1, y1] of each manifest line, by file.
std::map<std::string, std::array<double, 4>> FireBoxes(const fs::path& manifest) {
  std::map<std::string, std::array<double, 4>> boxes;
  std::ifstream in(manifest);
  for (std::string line; std::getline(in, line);) {
    std::array<double, 4> box{};
    if (std::sscanf(Field(line, "fire_box").c_str(), "[%lf", &box[0]) != 1) continue;
    const std::string text = line.substr(line.find("\"fire_box\":[") + 12);
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf", &box[0], &box[1], &box[2], &box[3]) == 4) {
      boxes[Field(line, "file")] = box;
    }
  }
  return boxes;
}

double Iou(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double w = std::max(0.0, std::min(a[2], b[2]) - std::max(a[0], b[0]) + 1);
  const double h = std::max(0.0, std::min(a[3], b[3]) - std::max(a[1], b[1]) + 1);
  const auto area = [](const std::array<double, 4>& x) { return (x[2] - x[0] + 1) * (x[3] - x[1] + 1); };
  return w * h / (area(a) + area(b) - w * h);
}

TEST_F(DatasetTest, ARegionThatKeepsBurningBurnsElsewhereInTheNextEpoch) {
  DatasetRequest r = Request(root_ / "a");
  r.region_history[1][1] = RegionState::kFire;  // region 1 burns in both epochs
  // The same view of region 1 early and late in epoch 0, and early in epoch 1.
  const Capture first = r.captures[0];
  ASSERT_EQ(first.region, 1);
  r.captures = {first, first, first};
  r.captures[1].content = 6;
  r.captures[1].t_s = 90.0;
  r.captures[2].content = 7;
  r.captures[2].t_s = 110.0;
  for (Capture& c : r.captures) c.frames = 1;
  r.test_frames_per_class = 0;
  WriteDataset(r, backend_, builder_);
  const auto boxes = FireBoxes(r.out_dir / "dataset" / "manifest.jsonl");
  ASSERT_EQ(boxes.size(), 3u) << "each view should show fire";
  const auto& early = boxes.at("tower_0/fire/c5_f0.png");
  // Within an epoch the fires stay where they are (their flames flicker); the next epoch's are
  // drawn anew.
  EXPECT_GT(Iou(early, boxes.at("tower_0/fire/c6_f0.png")), 0.7);
  EXPECT_LT(Iou(early, boxes.at("tower_0/fire/c7_f0.png")), 0.5);
}

FleetTrack::Fix Fix(double t_s, double x, double y, double z, bool dead = false) {
  return {t_s, Eigen::Vector3d(x, y, z), dead};
}

TEST(FleetAtTest, InterpolatesAndLeavesOutTheCameraAndTheDead) {
  FleetTrack track;
  track.uavs = {{Fix(0, 0, 0, 100), Fix(1, 10, 20, 90), Fix(2, 10, 20, 90)},
                {Fix(0, 5, 5, 50)},
                {Fix(0, 1, 1, 80), Fix(1, 1, 1, 0), Fix(2, 1, 1, 0, true)},
                {}};
  const std::vector<UavPose> at = FleetAt(track, 0.25, 1);  // UAV 1 is the camera
  ASSERT_EQ(at.size(), 2u);
  EXPECT_TRUE(at[0].p_W.isApprox(Eigen::Vector3d(2.5, 5.0, 97.5)));
  EXPECT_TRUE(at[1].p_W.isApprox(Eigen::Vector3d(1.0, 1.0, 60.0)));
  // Level and heading east: the controller holds yaw 0.
  EXPECT_TRUE(at[0].q_WB.isApprox(Eigen::Quaterniond::Identity()));
  // Before the first fix and after the last, held there; a dead UAV (from its dead fix on) and a
  // UAV without fixes are left out.
  const std::vector<UavPose> early = FleetAt(track, -3.0, -1);
  ASSERT_EQ(early.size(), 3u);
  EXPECT_TRUE(early[1].p_W.isApprox(Eigen::Vector3d(5, 5, 50)));
  const std::vector<UavPose> late = FleetAt(track, 7.0, -1);
  ASSERT_EQ(late.size(), 2u);
  EXPECT_TRUE(late[0].p_W.isApprox(Eigen::Vector3d(10, 20, 90)));
  EXPECT_EQ(FleetAt(track, 1.5, -1).size(), 3u);  // falling between its last live fix and death
  EXPECT_EQ(FleetAt(track, 2.0, -1).size(), 2u);
}

TEST_F(DatasetTest, AnotherUavBelowTheCameraIsInTheFrame) {
  DatasetRequest r = Request(root_ / "without");
  // UAV 1 films a default region from 50 m at t = 10 s, while UAV 0 crosses 4 m below its camera
  // (a 7.2 m wide view there: the 0.49 m quadrotor spans some 6 pixels of 96).
  const Eigen::Vector2d c = r.map.RegionCentre(3);
  r.captures = {Capture{0, 1, 3, RegionState::kDefault, 10.0, 1, Eigen::Vector3d(c.x(), c.y(), 50.0),
                        Eigen::Quaterniond::Identity(), 0}};
  r.cameras[0].width = r.cameras[0].height = 96;
  r.test_frames_per_class = 0;
  WriteDataset(r, backend_, builder_);
  const RgbaImage without = ReadPng(r.out_dir / "dataset" / "tower_0" / "default" / "c0_f0.png");

  r.fleet.uavs = {{Fix(0.0, c.x() - 10.0, c.y(), 46.0), Fix(20.0, c.x() + 10.0, c.y(), 46.0)},
                  {Fix(0.0, c.x(), c.y(), 50.0)}};
  r.out_dir = root_ / "with";
  WriteDataset(r, backend_, builder_);
  const fs::path frame = r.out_dir / "dataset" / "tower_0" / "default" / "c0_f0.png";
  const RgbaImage with = ReadPng(frame);
  ASSERT_EQ(with.rgba.size(), without.rgba.size());
  double su = 0, sv = 0;
  int changed = 0;
  for (int y = 0; y < with.height; ++y) {
    for (int x = 0; x < with.width; ++x) {
      const std::size_t k = (static_cast<std::size_t>(y) * with.width + x) * 4;
      if (with.rgba[k] == without.rgba[k] && with.rgba[k + 1] == without.rgba[k + 1] &&
          with.rgba[k + 2] == without.rgba[k + 2])
        continue;
      su += x + 0.5;
      sv += y + 0.5;
      ++changed;
    }
  }
  // The UAV, and only it: a few dozen pixels around the centre, straight below the camera.
  ASSERT_GT(changed, 10);
  EXPECT_LT(changed, 200);
  // 2 pixels: the quadrotor's pixels are its rotors and arms, symmetric about its centre of mass
  // up to its shading.
  EXPECT_NEAR(su / changed, 48.0, 2.0);
  EXPECT_NEAR(sv / changed, 48.0, 2.0);

  // The same request again: the same bytes.
  r.out_dir = root_ / "again";
  WriteDataset(r, backend_, builder_);
  EXPECT_TRUE(Files(root_ / "with" / "dataset") == Files(root_ / "again" / "dataset"));
}

TEST_F(DatasetTest, EachCameraAUavCarriesFilmsItsCapturesWithItsOwnChannels) {
  DatasetRequest r = Request(root_ / "cameras");
  // Every UAV has the nadir RGB camera; UAV 1 also a camera 30 deg below the horizon, turned a
  // quarter to the left of its heading, at 48 x 32, with depth and segmentation.
  sensors::Camera side;
  side.name = "side";
  side.uavs = {1};
  side.pitch_rad = -std::numbers::pi / 6;
  side.yaw_rad = std::numbers::pi / 2;
  side.width = 48;
  side.height = 32;
  side.channels = {Channel::kRgb, Channel::kDepth, Channel::kSegmentation};
  r.cameras.push_back(side);
  const DatasetSummary summary = WriteDataset(r, backend_, builder_);
  const fs::path dir = r.out_dir / "dataset";

  // Contents 1, 3 and 5 are UAV 1's (uav = id % 2), two frames each.
  EXPECT_EQ(summary.frames, 6 * 2 + 3 * 2);
  std::istringstream manifest(Slurp(dir / "manifest.jsonl"));
  int nadir = 0, sides = 0, first_frames = 0;
  for (std::string line; std::getline(manifest, line);) {
    const std::string file = Field(line, "file");
    if (Field(line, "sensor") == "nadir") {
      ++nadir;
      EXPECT_TRUE(file.ends_with("_nadir.png") || file.starts_with("test/")) << line;
      EXPECT_EQ(Field(line, "depth"), "") << line;
      continue;
    }
    ASSERT_EQ(Field(line, "sensor"), "side") << line;
    ++sides;
    EXPECT_EQ(Field(line, "uav"), "1") << line;
    EXPECT_TRUE(file.ends_with("_side.png")) << line;
    EXPECT_EQ(Field(line, "width"), "48");
    EXPECT_EQ(Field(line, "height"), "32");
    const RgbaImage rgb = ReadPng(dir / file);
    EXPECT_EQ(rgb.width, 48);
    EXPECT_EQ(rgb.height, 32);
    ASSERT_EQ(Field(line, "depth"), "depth/" + file);
    ASSERT_EQ(Field(line, "segmentation"), "segmentation/" + file);
    // Planar depth from 50 m up, 30 deg down: 100 m at the centre over flat ground, in
    // centimetres; buildings and trees only bring it closer.
    std::vector<std::uint16_t> depth = uavsim::testing::ReadGrey16(dir / "depth" / file);
    ASSERT_EQ(depth.size(), 48u * 32u);
    std::nth_element(depth.begin(), depth.begin() + depth.size() / 2, depth.end());
    EXPECT_GT(depth[depth.size() / 2], 40.0 / kDatasetDepthUnitM) << file;
    EXPECT_LT(depth[depth.size() / 2], 110.0 / kDatasetDepthUnitM) << file;
    const RgbaImage seg = ReadPng(dir / "segmentation" / file);
    EXPECT_EQ(seg.width, 48);
    if (file.find("_f0_") != std::string::npos) {
      ++first_frames;
      // The first frame is the recorded pose: heading east, so the camera looks north and down.
      const std::string q = line.substr(line.find("\"q_WC\":[") + 8);
      double w = 0, x = 0, y = 0, z = 0;
      ASSERT_EQ(std::sscanf(q.c_str(), "%lf,%lf,%lf,%lf", &w, &x, &y, &z), 4);
      const Eigen::Vector3d axis = Eigen::Quaterniond(w, x, y, z) * Eigen::Vector3d::UnitZ();
      EXPECT_LT((axis - Eigen::Vector3d(0.0, std::cos(std::numbers::pi / 6), -0.5)).norm(), 1e-6) << line;
    }
  }
  EXPECT_EQ(sides, 3 * 2);
  EXPECT_EQ(first_frames, 3) << "a side frame 0 of each of the 3 captures";
  EXPECT_EQ(nadir, 6 * 2 + summary.test_frames);  // the held-out set is the first camera's
}

}  // namespace
}  // namespace uavsim::render
