// Object-detection labels of a dataset's frames, from their segmentation, and the two files
// detectors read: COCO (`dataset/coco.json`) and YOLO (`dataset/yolo/`). docs/rendering.md,
// "Detection formats", says how instances are found and what each file holds.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "uavsim/render/image.h"

namespace uavsim::render {

/// How a dataset is laid out: ImageFolder (a folder a class, always written), and optionally the
/// detection formats beside it.
enum class DatasetFormat { kImageFolder, kCoco, kYolo };

/// "imagefolder", "coco", "yolo", in the enum's order.
std::vector<std::string> DatasetFormatNames();
/// The formats of a comma-separated list ("imagefolder,coco"). Throws std::invalid_argument
/// naming the entry and the allowed names for an unknown or repeated one, or an empty list.
std::vector<DatasetFormat> ParseDatasetFormats(const std::string& list);

/// The detection categories, in YOLO's class order: 0 fire, 1 smoke (COCO ids 1 and 2).
inline constexpr const char* kDetectionCategories[] = {"fire", "smoke"};

/// One fire or smoke instance: an 8-connected component of its class's pixels.
struct Instance {
  int category = 0;  ///< index into kDetectionCategories
  int x = 0;         ///< bounding box: left column, top row, width, height [pixels]
  int y = 0;
  int w = 0;
  int h = 0;
  long area = 0;  ///< pixels of the component
};

/// Components smaller than this many pixels are left out: a speck of a far flame or a smoke
/// fringe is not an object a detector can be asked to find.
inline constexpr long kMinInstancePixels = 9;

/// The fire and smoke instances of a frame, fire first, each class's in the order of their first
/// pixel (row by row from the top left).
std::vector<Instance> FindInstances(const SegmentationImage& segmentation);

/// One written frame with its instances.
struct LabelledImage {
  std::string file;   ///< relative to the dataset folder: "tower_0/fire/c12_f0.png"
  std::string split;  ///< "train" (the content frames) or "test" (the held-out set)
  int tower = -1;     ///< the tower that received it; -1 undelivered or test
  int width = 0;
  int height = 0;
  std::vector<Instance> instances;
};

/// Writes `dataset_dir`/coco.json (images, annotations, categories), atomically.
void WriteCoco(const std::filesystem::path& dataset_dir, const std::vector<LabelledImage>& images);

/// Writes `dataset_dir`/yolo/: images/<split>/ and labels/<split>/ (one `class cx cy w h` line an
/// instance, normalised to 0..1) and data.yaml. Each image is a hard link to the dataset's own
/// file (a copy where the file system has none), named after its path ("tower_0_fire_c12_f0.png").
void WriteYolo(const std::filesystem::path& dataset_dir, const std::vector<LabelledImage>& images);

}  // namespace uavsim::render
