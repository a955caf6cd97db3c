#include "uavsim/render/detection_labels.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "uavsim/records/writing.h"
#include "uavsim/render/segmentation.h"

namespace uavsim::render {
namespace fs = std::filesystem;
namespace {

constexpr SegClass kCategoryClass[] = {SegClass::kFire, SegClass::kSmoke};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

/// The components of the pixels of class `id`, by a flood fill from each unvisited pixel.
void AddComponents(const SegmentationImage& seg, int category, std::vector<Instance>& out) {
  const auto id = static_cast<std::uint8_t>(kCategoryClass[category]);
  std::vector<std::uint8_t> seen(seg.class_id.size(), 0);
  std::vector<int> stack;
  for (int start = 0; start < static_cast<int>(seg.class_id.size()); ++start) {
    if (seg.class_id[start] != id || seen[start]) continue;
    Instance c{category, seg.width, seg.height, -1, -1, 0};
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      const int x = p % seg.width, y = p / seg.width;
      ++c.area;
      c.x = std::min(c.x, x);
      c.y = std::min(c.y, y);
      c.w = std::max(c.w, x);  // the right and bottom edges until the end
      c.h = std::max(c.h, y);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= seg.width || ny >= seg.height) continue;
          const int q = ny * seg.width + nx;
          if (seg.class_id[q] == id && !seen[q]) {
            seen[q] = 1;
            stack.push_back(q);
          }
        }
      }
    }
    if (c.area < kMinInstancePixels) continue;
    c.w = c.w - c.x + 1;
    c.h = c.h - c.y + 1;
    out.push_back(c);
  }
}

/// "tower_0/fire/c12_f0.png" -> "tower_0_fire_c12_f0": unique, as the dataset's paths are.
std::string FlatStem(const std::string& file) {
  std::string stem = fs::path(file).replace_extension().string();
  std::replace(stem.begin(), stem.end(), '/', '_');
  return stem;
}

}  // namespace

std::vector<std::string> DatasetFormatNames() {
  return {"imagefolder", "coco", "yolo"};
}

std::vector<DatasetFormat> ParseDatasetFormats(const std::string& list) {
  const std::vector<std::string> names = DatasetFormatNames();
  std::vector<DatasetFormat> formats;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      throw std::invalid_argument("dataset format '" + name + "' is not one of " +
                                  JoinNames(names));
    }
    const auto format = static_cast<DatasetFormat>(it - names.begin());
    if (std::find(formats.begin(), formats.end(), format) != formats.end()) {
      throw std::invalid_argument("dataset format '" + name + "' is given twice");
    }
    formats.push_back(format);
    start = comma + 1;
  }
  return formats;
}

std::vector<Instance> FindInstances(const SegmentationImage& segmentation) {
  std::vector<Instance> instances;
  for (int category = 0; category < static_cast<int>(std::size(kDetectionCategories)); ++category) {
    AddComponents(segmentation, category, instances);
  }
  return instances;
}

void WriteCoco(const fs::path& dataset_dir, const std::vector<LabelledImage>& images) {
  using Json = nlohmann::ordered_json;
  Json image_list = Json::array();
  Json annotations = Json::array();
  for (size_t i = 0; i < images.size(); ++i) {
    const LabelledImage& image = images[i];
    const int image_id = static_cast<int>(i) + 1;
    image_list.push_back({{"id", image_id},
                          {"file_name", image.file},
                          {"width", image.width},
                          {"height", image.height},
                          {"split", image.split},
                          {"tower", image.tower}});
    for (const Instance& c : image.instances) {
      annotations.push_back({{"id", static_cast<int>(annotations.size()) + 1},
                             {"image_id", image_id},
                             {"category_id", c.category + 1},
                             {"bbox", {c.x, c.y, c.w, c.h}},
                             {"area", c.area},
                             {"iscrowd", 0}});
    }
  }
  Json categories = Json::array();
  for (int k = 0; k < static_cast<int>(std::size(kDetectionCategories)); ++k) {
    categories.push_back(
        {{"id", k + 1}, {"name", kDetectionCategories[k]}, {"supercategory", "hazard"}});
  }
  Json coco;
  coco["info"] = {
      {"description", "uavsim dataset: fire and smoke instances from the renderer's segmentation"}};
  coco["images"] = std::move(image_list);
  coco["annotations"] = std::move(annotations);
  coco["categories"] = std::move(categories);
  records::WriteTextAtomically(dataset_dir / "coco.json", coco.dump(1) + "\n");
}

void WriteYolo(const fs::path& dataset_dir, const std::vector<LabelledImage>& images) {
  const fs::path yolo = dataset_dir / "yolo";
  bool has_test = false;
  for (const LabelledImage& image : images) {
    fs::create_directories(yolo / "images" / image.split);
    fs::create_directories(yolo / "labels" / image.split);
    has_test = has_test || image.split == "test";
    const std::string stem = FlatStem(image.file);
    const fs::path target =
        yolo / "images" / image.split / (stem + fs::path(image.file).extension().string());
    std::error_code linked;
    fs::create_hard_link(dataset_dir / image.file, target, linked);
    if (linked) fs::copy_file(dataset_dir / image.file, target);
    std::string lines;
    for (const Instance& c : image.instances) {
      char line[96];
      std::snprintf(line, sizeof line, "%d %.6f %.6f %.6f %.6f\n", c.category,
                    (c.x + 0.5 * c.w) / image.width, (c.y + 0.5 * c.h) / image.height,
                    static_cast<double>(c.w) / image.width,
                    static_cast<double>(c.h) / image.height);
      lines += line;
    }
    records::WriteTextAtomically(yolo / "labels" / image.split / (stem + ".txt"), lines);
  }
  std::string yaml =
      "# uavsim dataset: fire and smoke instances (docs/rendering.md, \"Detection formats\")\n";
  yaml += "path: .\ntrain: images/train\nval: images/" + std::string(has_test ? "test" : "train") +
          "\n";
  yaml += "nc: " + std::to_string(std::size(kDetectionCategories)) + "\nnames: [";
  for (size_t k = 0; k < std::size(kDetectionCategories); ++k)
    yaml += (k ? ", " : "") + std::string(kDetectionCategories[k]);
  records::WriteTextAtomically(yolo / "data.yaml", yaml + "]\n");
}

}  // namespace uavsim::render
