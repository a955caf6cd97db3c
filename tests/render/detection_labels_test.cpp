// Detection labels: instances found in segmentations drawn by hand (boxes and areas known), the
// COCO and YOLO files written from them, and a rendered dataset whose instances agree with its
// manifest's pixel counts and boxes.
#include "uavsim/render/detection_labels.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.h"
#include "uavsim/render/asset_library.h"
#include "uavsim/render/dataset.h"
#include "uavsim/render/render_backend.h"
#include "uavsim/render/scene_builder.h"
#include "uavsim/render/segmentation.h"

namespace uavsim::render {
namespace {

namespace fs = std::filesystem;
using records::Capture;
using Json = nlohmann::json;

SegmentationImage Blank(int w, int h) {
  return {w, h, std::vector<std::uint8_t>(static_cast<size_t>(w) * h, 0)};
}

void Fill(SegmentationImage& seg, SegClass id, int x0, int y0, int w, int h) {
  for (int y = y0; y < y0 + h; ++y) {
    for (int x = x0; x < x0 + w; ++x)
      seg.class_id[static_cast<size_t>(y) * seg.width + x] = static_cast<std::uint8_t>(id);
  }
}

bool Same(const Instance& a, const Instance& b) {
  return a.category == b.category && a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h &&
         a.area == b.area;
}

TEST(FindInstances, ComponentsAreEightConnectedAndSpecksAreLeftOut) {
  SegmentationImage seg = Blank(40, 30);
  Fill(seg, SegClass::kFire, 2, 3, 4, 5);     // 20 px
  Fill(seg, SegClass::kFire, 6, 8, 3, 3);     // touches the first at a corner only: one instance
  Fill(seg, SegClass::kFire, 20, 20, 2, 4);   // 8 px: under kMinInstancePixels
  Fill(seg, SegClass::kSmoke, 10, 0, 12, 6);  // 72 px, beside a building
  Fill(seg, SegClass::kBuilding, 22, 0, 5, 5);
  Fill(seg, SegClass::kSmoke, 30, 10, 3, 3);  // 9 px: just kept
  const std::vector<Instance> found = FindInstances(seg);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_TRUE(Same(found[0], {0, 2, 3, 7, 8, 29}));
  EXPECT_TRUE(Same(found[1], {1, 10, 0, 12, 6, 72}));
  EXPECT_TRUE(Same(found[2], {1, 30, 10, 3, 3, 9}));
}

TEST(FindInstances, AFrameWithoutFireOrSmokeHasNone) {
  SegmentationImage seg = Blank(16, 16);
  Fill(seg, SegClass::kTree, 0, 0, 16, 8);
  EXPECT_TRUE(FindInstances(seg).empty());
}

TEST(DatasetFormats, ParseNamesEveryWrongEntry) {
  EXPECT_EQ(ParseDatasetFormats("imagefolder,coco,yolo"),
            (std::vector<DatasetFormat>{DatasetFormat::kImageFolder, DatasetFormat::kCoco,
                                        DatasetFormat::kYolo}));
  EXPECT_EQ(ParseDatasetFormats("yolo"), std::vector<DatasetFormat>{DatasetFormat::kYolo});
  for (const std::string bad : {"voc", "coco,", "", "coco,coco"}) {
    try {
      ParseDatasetFormats(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_TRUE(message.find("imagefolder, coco, yolo") != std::string::npos ||
                  message.find("given twice") != std::string::npos)
          << message;
    }
  }
}

class DetectionFiles : public ::testing::Test {
 protected:
  DetectionFiles() : scratch_("detection_files") {
    fs::create_directories(scratch_ / "tower_0/fire");
    fs::create_directories(scratch_ / "test/smoke");
    std::ofstream(scratch_ / "tower_0/fire/c3_f1.png") << "png one";
    std::ofstream(scratch_ / "test/smoke/t000000.png") << "png two";
    images_ = {{"tower_0/fire/c3_f1.png",
                "train",
                0,
                200,
                100,
                {{0, 10, 20, 30, 40, 900}, {1, 0, 0, 200, 100, 5000}}},
               {"test/smoke/t000000.png", "test", -1, 200, 100, {}}};
  }
  uavsim::testing::ScratchDir scratch_;
  std::vector<LabelledImage> images_;
};

TEST_F(DetectionFiles, CocoHoldsImagesAnnotationsAndCategories) {
  WriteCoco(scratch_.path(), images_);
  const Json coco = Json::parse(uavsim::testing::ReadFile(scratch_ / "coco.json"));
  ASSERT_EQ(coco["images"].size(), 2u);
  EXPECT_EQ(coco["images"][0]["file_name"], "tower_0/fire/c3_f1.png");
  EXPECT_EQ(coco["images"][0]["width"], 200);
  EXPECT_EQ(coco["images"][1]["split"], "test");
  ASSERT_EQ(coco["annotations"].size(), 2u);
  const Json& fire = coco["annotations"][0];
  EXPECT_EQ(fire["image_id"], coco["images"][0]["id"]);
  EXPECT_EQ(fire["bbox"], Json::array({10, 20, 30, 40}));
  EXPECT_EQ(fire["area"], 900);
  EXPECT_EQ(fire["iscrowd"], 0);
  EXPECT_NE(fire["id"], coco["annotations"][1]["id"]);
  std::map<int, std::string> names;
  for (const Json& c : coco["categories"]) names[c["id"]] = c["name"];
  EXPECT_EQ(names, (std::map<int, std::string>{{1, "fire"}, {2, "smoke"}}));
  EXPECT_EQ(names[fire["category_id"]], "fire");
  EXPECT_EQ(names[coco["annotations"][1]["category_id"]], "smoke");
}

TEST_F(DetectionFiles, YoloLabelsAreNormalisedCentresAndTheImagesTheDatasetsOwn) {
  WriteYolo(scratch_.path(), images_);
  const fs::path yolo = scratch_ / "yolo";
  // Fire: centre (10 + 15, 20 + 20) of 200 x 100, size 30 x 40; smoke: the whole frame.
  EXPECT_EQ(uavsim::testing::ReadFile(yolo / "labels/train/tower_0_fire_c3_f1.txt"),
            "0 0.125000 0.400000 0.150000 0.400000\n1 0.500000 0.500000 1.000000 1.000000\n");
  EXPECT_EQ(uavsim::testing::ReadFile(yolo / "labels/test/test_smoke_t000000.txt"), "");
  const fs::path image = yolo / "images/train/tower_0_fire_c3_f1.png";
  EXPECT_EQ(uavsim::testing::ReadFile(image), "png one");
  struct stat a {
  }, b{};
  ASSERT_EQ(::stat(image.c_str(), &a), 0);
  ASSERT_EQ(::stat((scratch_ / "tower_0/fire/c3_f1.png").c_str(), &b), 0);
  EXPECT_EQ(a.st_ino, b.st_ino) << "the image is a hard link, not a copy";
  EXPECT_TRUE(fs::exists(yolo / "images/test/test_smoke_t000000.png"));
  EXPECT_EQ(
      uavsim::testing::ReadFile(yolo / "data.yaml"),
      "# uavsim dataset: fire and smoke instances (docs/rendering.md, \"Detection formats\")\n"
      "path: .\ntrain: images/train\nval: images/test\nnc: 2\nnames: [fire, smoke]\n");
}

TEST(DetectionDataset, InstancesAgreeWithTheManifestOfARenderedDataset) {
  const uavsim::testing::ScratchDir scratch("detection_dataset");
  AssetLibrary library(UAVSIM_ASSETS_DIR);
  const SceneBuilder builder(library);
  OsMesaBackend backend(library);
  DatasetRequest r;
  r.map = {375.0, 3};
  r.towers = {{{187.5, 187.5}, 30.0}};
  r.region_history = {std::vector<world::RegionState>(9, world::RegionState::kFire)};
  r.region_history[0][4] = world::RegionState::kSmoke;
  for (int id = 0; id < 9; ++id) {
    const Eigen::Vector2d c = r.map.RegionCentre(id);
    r.captures.push_back(Capture{id, 0, id, r.region_history[0][id], 10.0 + id, 2,
                                 Eigen::Vector3d(c.x(), c.y(), 60.0),
                                 Eigen::Quaterniond::Identity(), 0});
  }
  r.cameras[0].width = 96;
  r.cameras[0].height = 96;
  r.test_frames_per_class = 2;
  r.out_dir = scratch.path();
  r.formats = {DatasetFormat::kImageFolder, DatasetFormat::kCoco, DatasetFormat::kYolo};
  WriteDataset(r, backend, builder);
  const fs::path dir = scratch / "dataset";
  const Json coco = Json::parse(uavsim::testing::ReadFile(dir / "coco.json"));
  std::map<std::string, Json> manifest;
  std::istringstream lines(uavsim::testing::ReadFile(dir / "manifest.jsonl"));
  for (std::string line; std::getline(lines, line);) {
    const Json entry = Json::parse(line);
    manifest[entry["file"]] = entry;
  }
  ASSERT_EQ(coco["images"].size(), manifest.size()) << "one COCO image a frame";
  std::map<int, std::array<long, 2>> area;  // image id: fire, smoke instance pixels
  int fire_instances = 0;
  std::map<int, std::string> file_of;
  for (const Json& image : coco["images"]) file_of[image["id"]] = image["file_name"];
  for (const Json& a : coco["annotations"]) {
    const int k = a["category_id"].get<int>() - 1;
    area[a["image_id"]][k] += a["area"].get<long>();
    fire_instances += k == 0;
    // Inside the frame, and inside the class's box of the manifest ([x0, y0, x1, y1)).
    const Json& box = manifest.at(file_of.at(a["image_id"]))[k == 0 ? "fire_box" : "smoke_box"];
    ASSERT_FALSE(box.is_null());
    EXPECT_GE(a["bbox"][0].get<int>(), box[0].get<int>());
    EXPECT_GE(a["bbox"][1].get<int>(), box[1].get<int>());
    EXPECT_LE(a["bbox"][0].get<int>() + a["bbox"][2].get<int>(), box[2].get<int>());
    EXPECT_LE(a["bbox"][1].get<int>() + a["bbox"][3].get<int>(), box[3].get<int>());
  }
  EXPECT_GT(fire_instances, 0) << "a town on fire shows fire";
  std::map<int, int> instances;  // image id: annotations
  for (const Json& a : coco["annotations"]) ++instances[a["image_id"].get<int>()];
  std::array<long, 2> instance_pixels{}, class_pixels{};
  for (const auto& [id, file] : file_of) {
    // Instances cover a class's pixels but its specks: never more than the manifest counts.
    const long fire = manifest.at(file)["fire_pixels"].get<long>();
    const long smoke = manifest.at(file)["smoke_pixels"].get<long>();
    EXPECT_LE(area[id][0], fire) << file;
    EXPECT_LE(area[id][1], smoke) << file;
    instance_pixels[0] += area[id][0];
    instance_pixels[1] += area[id][1];
    class_pixels[0] += fire;
    class_pixels[1] += smoke;
    // The image's own YOLO label file, a line an instance, as COCO has them.
    std::string stem = fs::path(file).replace_extension().string();
    std::replace(stem.begin(), stem.end(), '/', '_');
    const fs::path label =
        dir / "yolo/labels" / (manifest.at(file)["tower"] == -1 ? "test" : "train") / (stem + ".txt");
    ASSERT_TRUE(fs::exists(label)) << label;
    const std::string text = uavsim::testing::ReadFile(label);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), instances[id]) << label;
  }
  // The specks left out (under kMinInstancePixels) are a sliver of each class's pixels: measured,
  // 8,900 of 8,903 fire pixels and all 14,387 smoke pixels are in instances.
  EXPECT_GE(instance_pixels[0], 0.99 * class_pixels[0]);
  EXPECT_GE(instance_pixels[1], 0.99 * class_pixels[1]);
}

}  // namespace
}  // namespace uavsim::render
