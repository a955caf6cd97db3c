#include "uavsim/render/dataset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <variant>

#include "uavsim/render/detection_labels.h"
#include "uavsim/render/image.h"
#include "uavsim/records/writing.h"
#include "uavsim/render/segmentation.h"
#include "uavsim/world/random.h"

namespace uavsim::render {
namespace {

namespace fs = std::filesystem;
using records::Capture;
using records::FleetTrack;
using world::RegionState;

using world::Mix;
using Rng = world::SplitMix64;

// The frames of a content are taken kFrameSpacingS apart as the UAV flies on (20 m apart at the
// cruise speed, a ninth of the footprint from 100 m), each from where the UAV then is; the gimbal
// pans +- kJitterYawRad and the pose is jittered by a few metres, so that a content's frames are
// views of one place, not copies of one view.
constexpr double kFrameSpacingS = 1.0;
constexpr double kJitterYawRad = 45.0 * std::numbers::pi / 180;  // frames k > 0: +- yaw
constexpr double kJitterXyM = 3.0;                               // and +- position, per axis
constexpr double kJitterZM = 1.0;
// Test-set camera heights: the captures' band +- kTestAltitudeMarginM, or kTestAltitudeM without
// captures [m].
constexpr double kTestAltitudeMarginM = 5.0;
constexpr double kTestAltitudeM[2] = {90.0, 110.0};

std::string ClassName(RegionState s) { return std::string(world::RegionStateName(s)); }

struct Counts {
  long fire = 0;
  long smoke = 0;
  std::optional<records::PixelBox> fire_box, smoke_box;
};

Counts Count(const SegmentationImage& seg) {
  Counts c;
  std::array<int, 4> fb{seg.width, seg.height, -1, -1}, sb = fb;
  for (int y = 0; y < seg.height; ++y) {
    for (int x = 0; x < seg.width; ++x) {
      const auto id = static_cast<SegClass>(seg.class_id[static_cast<size_t>(y) * seg.width + x]);
      std::array<int, 4>* b = nullptr;
      if (id == SegClass::kFire) {
        ++c.fire;
        b = &fb;
      } else if (id == SegClass::kSmoke) {
        ++c.smoke;
        b = &sb;
      }
      if (b) {
        (*b)[0] = std::min((*b)[0], x);
        (*b)[1] = std::min((*b)[1], y);
        (*b)[2] = std::max((*b)[2], x + 1);
        (*b)[3] = std::max((*b)[3], y + 1);
      }
    }
  }
  if (c.fire > 0) c.fire_box = fb;
  if (c.smoke > 0) c.smoke_box = sb;
  return c;
}

RegionState LabelOfCounts(const Counts& c, long pixels) {
  if (pixels > 0 && c.fire >= kFireFraction * pixels) return RegionState::kFire;
  if (pixels > 0 && c.smoke >= kSmokeFraction * pixels) return RegionState::kSmoke;
  return RegionState::kDefault;
}

/// A frame's image of one channel, as its file holds it.
using ChannelImage = std::variant<RgbImage, DepthImage, SegmentationImage>;

void WriteChannelPng(const fs::path& file, const ChannelImage& image) {
  if (const auto* rgb = std::get_if<RgbImage>(&image)) WritePng(file, *rgb);
  if (const auto* depth = std::get_if<DepthImage>(&image)) WriteDepthPng(file, *depth, kDatasetDepthUnitM);
  if (const auto* seg = std::get_if<SegmentationImage>(&image)) WriteSegmentationPng(file, *seg);
}

/// WriteChannelPng on threads of its own, so that the caller renders the next frames while the
/// last ones are compressed: deflate costs about as much CPU as drawing a 224 x 224 frame, and the
/// cores drawing it sat idle while the caller compressed (docs/rendering.md). Each file gets the
/// bytes WriteChannelPng gives it on the calling thread; only the order in which files appear
/// changes. At most kQueued images wait, so memory stays bounded when compressing falls behind.
/// The first failure is rethrown by the next Write or Finish; the rest of the queue is dropped.
class PngWriters {
 public:
  explicit PngWriters(unsigned threads) {
    for (unsigned k = 0; k < std::max(threads, 1u); ++k) workers_.emplace_back([this] { Run(); });
  }
  ~PngWriters() { Stop(); }
  PngWriters(const PngWriters&) = delete;
  PngWriters& operator=(const PngWriters&) = delete;

  /// Queues `image` for `file`, waiting while kQueued images wait already.
  void Write(fs::path file, ChannelImage image) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queued_.size() < kQueued || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    queued_.push_back({std::move(file), std::move(image)});
    changed_.notify_all();
  }

  /// Drops what is queued and waits for the files being written: only on an exception's way out,
  /// when the files are not needed.
  void Stop() {
    {
      const std::lock_guard lock(mutex_);
      queued_.clear();
      closing_ = true;
    }
    changed_.notify_all();
    for (std::thread& w : workers_) {
      if (w.joinable()) w.join();
    }
  }

  /// Waits until every file queued so far is written; rethrows the first failure.
  void Finish() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return (queued_.empty() && writing_ == 0) || failure_; });
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  static constexpr std::size_t kQueued = 16;  // 2.4 MB of 224 x 224 frames

  struct Job {
    fs::path file;
    ChannelImage image;
  };

  void Run() noexcept {
    std::unique_lock lock(mutex_);
    for (;;) {
      changed_.wait(lock, [&] { return !queued_.empty() || closing_; });
      if (queued_.empty()) return;  // closing and drained
      const Job job = std::move(queued_.front());
      queued_.pop_front();
      ++writing_;
      changed_.notify_all();  // room in the queue
      lock.unlock();
      std::exception_ptr error;
      try {
        WriteChannelPng(job.file, job.image);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      --writing_;
      if (error && !failure_) {
        failure_ = error;
        queued_.clear();
      }
      changed_.notify_all();  // a file written, or a failure to report
    }
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queued_;
  int writing_ = 0;             // files taken from the queue and not yet written
  bool closing_ = false;        // the threads end once the queue is empty
  std::exception_ptr failure_;  // the first error
  std::vector<std::thread> workers_;
};

Eigen::Quaterniond Yaw(double rad) { return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ())); }

SceneSpec BuildScene(const DatasetRequest& r, const SceneBuilder& builder,
                     const std::vector<RegionState>& states, std::uint64_t layout_seed,
                     std::uint64_t event_seed) {
  SceneLayout layout;
  layout.map = r.map;
  layout.states = states;
  layout.towers = r.towers;
  layout.layout_seed = layout_seed;
  layout.event_seed = event_seed;
  layout.wind_xy_mps = r.wind_xy_mps;
  return builder.Build(layout);
}

}  // namespace

SceneSpec ContentScene(const DatasetRequest& request, const SceneBuilder& builder, int epoch) {
  return BuildScene(request, builder, request.region_history.at(static_cast<size_t>(epoch)),
                    RunLayoutSeed(request.seed), RunEventSeed(request.seed, epoch));
}

CameraView DrawCarried(RenderBackend& backend, const sensors::Camera& camera, const Eigen::Vector3d& p_W,
                 const Eigen::Quaterniond& q_WB, double t_s, std::vector<UavPose> uavs, double hour,
                 const Channels& channels, Frame* frame) {
  CameraView view;
  view.spec = SpecOf(camera);
  view.pose = GimbalCameraPose(p_W, q_WB, view.spec.gimbal_pitch_rad, view.spec.gimbal_yaw_rad);
  SceneSnapshot snap;
  snap.t_s = t_s;
  snap.uavs = std::move(uavs);
  snap.atmosphere.hour = hour;
  backend.Render(snap, view, channels, frame);
  return view;
}

std::vector<UavPose> FleetAt(const FleetTrack& track, double t_s, int except_uav) {
  std::vector<UavPose> poses;
  for (int id = 0; id < static_cast<int>(track.uavs.size()); ++id) {
    if (id == except_uav) continue;
    if (const auto p_W = track.PositionAt(id, t_s)) poses.push_back({*p_W, Eigen::Quaterniond::Identity()});
  }
  return poses;
}

world::RegionState LabelOf(const SegmentationImage& segmentation) {
  return LabelOfCounts(Count(segmentation),
                       static_cast<long>(segmentation.width) * segmentation.height);
}

std::uint64_t RunLayoutSeed(std::uint64_t run_seed) { return Mix(run_seed, 1); }

std::uint64_t RunEventSeed(std::uint64_t run_seed, int epoch) {
  return Mix(Mix(run_seed, 2), static_cast<std::uint64_t>(epoch));
}

namespace {

/// One dataset being written: its frames, in the order they are drawn, go to a `.partial` folder
/// with their manifest lines (and detection labels where asked), and Finish swaps it in.
class DatasetWriter {
 public:
  DatasetWriter(const DatasetRequest& r, RenderBackend& backend, const SceneBuilder& builder)
      : r_(r),
        backend_(backend),
        builder_(builder),
        layout_seed_(RunLayoutSeed(r.seed)),
        final_dir_(r.out_dir / records::kDatasetDir),
        dir_(r.out_dir / (std::string(records::kDatasetDir) + ".partial")),
        detection_(std::find_if(r.formats.begin(), r.formats.end(), [](DatasetFormat f) {
                     return f != DatasetFormat::kImageFolder;
                   }) != r.formats.end()),
        // One compressing thread a core: they share the cores with llvmpipe's rasteriser threads
        // and take up what drawing leaves idle.
        pngs_(std::thread::hardware_concurrency()) {
    if (r.cameras.empty()) throw std::invalid_argument("WriteDataset: no camera");
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  /// A dataset left unfinished (a failed write, a failed render) takes its partial folder with it.
  ~DatasetWriter() {
    if (finished_) return;
    pngs_.Stop();
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  void WriteContentFrames();
  void WriteTestFrames();
  DatasetSummary Finish();

 private:
  struct Drawn {
    int camera = 0;  ///< in the request's cameras
    CameraView view;
    SceneSnapshot snap;
    Counts counts;
    RegionState label = RegionState::kDefault;
  };

  int EpochOf(const Capture& c) const {
    const int last_epoch = static_cast<int>(r_.region_history.size()) - 1;
    return std::clamp(static_cast<int>(std::floor(c.t_s / r_.epoch_s)), 0, last_epoch);
  }
  /// Draws camera `camera` carried at p, q at time t_s with `uavs` in view, and labels the frame.
  Drawn Draw(int camera, const Eigen::Vector3d& p, const Eigen::Quaterniond& q, double t_s,
             std::vector<UavPose> uavs);
  void WriteCapture(const Capture& c);
  /// Queues the drawn frame as `rel` with its manifest line and, where asked, its instances.
  void Keep(const std::string& rel, const Drawn& d, int tower, int uav, int content, int region,
            RegionState region_state, const char* split);
  void WriteManifest() const;

  const DatasetRequest& r_;
  RenderBackend& backend_;
  const SceneBuilder& builder_;
  const std::uint64_t layout_seed_;
  const fs::path final_dir_;
  const fs::path dir_;
  const bool detection_;  // a detection format is asked for: instances are found
  std::vector<Capture> captures_;
  std::string manifest_;
  std::vector<LabelledImage> labelled_;
  DatasetSummary summary_;
  Frame frame_;
  PngWriters pngs_;
  bool finished_ = false;  // dataset.partial became dataset
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

DatasetWriter::Drawn DatasetWriter::Draw(int camera, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                         double t_s, std::vector<UavPose> uavs) {
  Drawn d;
  d.camera = camera;
  d.snap.t_s = t_s;
  // The segmentation labels every frame; depth is read only for a camera that records it.
  const sensors::Camera& carried = r_.cameras[static_cast<size_t>(camera)];
  d.view = DrawCarried(backend_, carried, p, q, t_s, std::move(uavs), r_.hour,
              carried.Records(Channel::kDepth) ? Channels{Channel::kRgb, Channel::kDepth, Channel::kSegmentation}
                                               : Channels{Channel::kRgb, Channel::kSegmentation},
              &frame_);
  d.counts = Count(frame_.segmentation);
  d.label = LabelOfCounts(d.counts, static_cast<long>(d.view.spec.width) * d.view.spec.height);
  return d;
}

void DatasetWriter::Keep(const std::string& rel, const Drawn& d, int tower, int uav, int content, int region,
                         RegionState region_state, const char* split) {
  const sensors::Camera& camera = r_.cameras[static_cast<size_t>(d.camera)];
  const CameraSpec& spec = d.view.spec;
  if (detection_) labelled_.push_back({rel, split, tower, spec.width, spec.height, FindInstances(frame_.segmentation)});
  const records::ManifestEntry entry{
      .file = rel,
      .sensor = r_.cameras.size() > 1 ? camera.name : std::string(),
      .depth_file = camera.Records(Channel::kDepth) ? "depth/" + rel : std::string(),
      .segmentation_file = camera.Records(Channel::kSegmentation) ? "segmentation/" + rel : std::string(),
      .label = d.label,
      .tower = tower,
      .uav = uav,
      .content = content,
      .region = region,
      .region_state = region_state,
      .t_s = d.snap.t_s,
      .p_WC = d.view.pose.p_WC,
      .q_WC = d.view.pose.q_WC,
      .width = spec.width,
      .height = spec.height,
      .fov_deg = spec.vertical_fov_rad * 180.0 / std::numbers::pi,
      .focal_px = spec.focal_px(),
      .fire_pixels = d.counts.fire,
      .smoke_pixels = d.counts.smoke,
      .fire_box = d.counts.fire_box,
      .smoke_box = d.counts.smoke_box};
  if (!entry.depth_file.empty()) {
    fs::create_directories((dir_ / entry.depth_file).parent_path());
    pngs_.Write(dir_ / entry.depth_file, std::move(frame_.depth));
  }
  if (!entry.segmentation_file.empty()) {
    fs::create_directories((dir_ / entry.segmentation_file).parent_path());
    pngs_.Write(dir_ / entry.segmentation_file, frame_.segmentation);  // a copy: the next frame reuses the buffer
  }
  pngs_.Write(dir_ / rel, std::move(frame_.rgb));
  manifest_ += records::ManifestLine(entry);
}

void DatasetWriter::WriteContentFrames() {
  captures_ = r_.captures;
  std::stable_sort(captures_.begin(), captures_.end(), [&](const Capture& a, const Capture& b) {
    const int ea = EpochOf(a), eb = EpochOf(b);
    return ea != eb ? ea < eb : a.content < b.content;
  });
  int scene_epoch = -1;
  for (const Capture& c : captures_) {
    if (c.region < 0 || c.region >= r_.map.region_count())
      throw std::invalid_argument("WriteDataset: content " + std::to_string(c.content) +
                                  " has no region on the map");
    const int e = EpochOf(c);
    if (e != scene_epoch) {  // captures are sorted by epoch: one scene per epoch
      backend_.SetScene(ContentScene(r_, builder_, e));
      scene_epoch = e;
    }
    WriteCapture(c);
  }
}

void DatasetWriter::WriteCapture(const Capture& c) {
  const std::string tower_dir = c.tower >= 0 ? "tower_" + std::to_string(c.tower) : std::string("undelivered");
  std::vector<int> cameras;  // the capturing UAV's, in the request's order
  for (size_t i = 0; i < r_.cameras.size(); ++i) {
    if (r_.cameras[i].CarriedBy(c.uav)) cameras.push_back(static_cast<int>(i));
  }
  const std::optional<Eigen::Vector3d> track_at_capture = r_.fleet.PositionAt(c.uav, c.t_s);
  for (int k = 0; k < c.frames; ++k) {
    const double t_s = c.t_s + k * kFrameSpacingS;
    Eigen::Vector3d p = c.p_W;
    Eigen::Quaterniond q = c.q_WB;
    // Where the UAV went since the capture, from its track (none without one); frame 0 is the
    // recorded pose itself.
    const std::optional<Eigen::Vector3d> track_now = r_.fleet.PositionAt(c.uav, t_s);
    if (k > 0 && track_at_capture && track_now) p += *track_now - *track_at_capture;
    if (k > 0) {  // later frames are jittered around that
      Rng rng{Mix(Mix(r_.seed, static_cast<std::uint64_t>(c.content)), static_cast<std::uint64_t>(k))};
      q = Yaw(rng.Uniform(-kJitterYawRad, kJitterYawRad)) * q;
      p += Eigen::Vector3d(rng.Uniform(-kJitterXyM, kJitterXyM), rng.Uniform(-kJitterXyM, kJitterXyM),
                           rng.Uniform(-kJitterZM, kJitterZM));
    }
    // Each camera films the same instant from the same carrier; with several, names say which.
    for (const int camera : cameras) {
      const Drawn d = Draw(camera, p, q, t_s, FleetAt(r_.fleet, t_s, c.uav));
      const std::string suffix = r_.cameras.size() > 1 ? "_" + r_.cameras[static_cast<size_t>(camera)].name : "";
      const std::string rel = tower_dir + "/" + ClassName(d.label) + "/c" + std::to_string(c.content) + "_f" +
                              std::to_string(k) + suffix + ".png";
      fs::create_directories((dir_ / rel).parent_path());
      Keep(rel, d, c.tower, c.uav, c.content, c.region, c.state, "train");
      ++summary_.frames;
      ++summary_.per_class[static_cast<int>(d.label)];
    }
  }
}

// Held-out set: random region states (a fresh draw every renders_per_draw renders), poses over a
// random region of the state still wanted; a frame is kept under the class its pixels give, if
// that class still wants frames. The run's own town, as the towers watch one town, but fires and
// smoke of their own (other seeds) in random regions: a model that learnt which places burnt in
// the run rather than what fire looks like fails here.
void DatasetWriter::WriteTestFrames() {
  const int want = r_.test_frames_per_class;
  if (want <= 0) return;
  for (const char* cls : {"default", "smoke", "fire"}) fs::create_directories(dir_ / "test" / cls);
  Rng rng{Mix(r_.seed, 3)};
  // A draw serves kRendersPerDraw renders per 100 regions of the map: 24 on the paper's map,
  // 2,400 on the city's 10,000 regions, whose scene takes seconds to build and whose one draw
  // already holds thousands of regions of each state (docs/rendering.md, "At city scale").
  constexpr int kRendersPerDraw = 24;
  const int renders_per_draw = kRendersPerDraw * std::max(1, r_.map.region_count() / 100);
  const long max_renders = 200L * 3 * want + 1000;
  std::vector<RegionState> states(static_cast<size_t>(r_.map.region_count()));
  int draw = 0, since_draw = renders_per_draw;
  auto missing = [&] {
    return std::any_of(summary_.test_per_class.begin(), summary_.test_per_class.end(),
                       [&](int have) { return have < want; });
  };
  const double region_m = r_.map.region_size_m();
  // The camera heights the fleet flew at (its survey layers), a few metres either way: the test
  // set judges the towers' models on the views they will be given, from anywhere over any
  // region at any heading.
  double low_m = kTestAltitudeM[0], high_m = kTestAltitudeM[1];
  if (!captures_.empty()) {
    const auto [lowest, highest] = std::minmax_element(
        captures_.begin(), captures_.end(), [](const Capture& a, const Capture& b) { return a.p_W.z() < b.p_W.z(); });
    low_m = lowest->p_W.z() - kTestAltitudeMarginM;
    high_m = highest->p_W.z() + kTestAltitudeMarginM;
  }
  while (missing()) {
    if (summary_.test_renders >= max_renders)
      throw std::runtime_error("WriteDataset: could not fill the test set after " +
                               std::to_string(summary_.test_renders) + " renders");
    if (since_draw >= renders_per_draw) {
      for (auto& s : states) s = static_cast<RegionState>(rng.Below(3));
      backend_.SetScene(BuildScene(r_, builder_, states, layout_seed_, Mix(r_.seed, 5 + draw)));
      ++draw;
      since_draw = 0;
    }
    // The class to aim at: the first one still short, then a region of that state.
    int target = 0;
    while (summary_.test_per_class[target] >= want) ++target;
    std::vector<int> candidates;
    for (int i = 0; i < static_cast<int>(states.size()); ++i)
      if (static_cast<int>(states[i]) == target) candidates.push_back(i);
    ++summary_.test_renders;
    if (candidates.empty()) {
      since_draw = renders_per_draw;  // none of that state in this draw: draw again
      continue;
    }
    const int region = candidates[static_cast<size_t>(rng.Below(static_cast<int>(candidates.size())))];
    const Eigen::Vector2d centre = r_.map.RegionCentre(region);
    const Eigen::Vector3d p(centre.x() + rng.Uniform(-0.4, 0.4) * region_m,
                            centre.y() + rng.Uniform(-0.4, 0.4) * region_m, rng.Uniform(low_m, high_m));
    const Eigen::Quaterniond q = Yaw(rng.Uniform(-std::numbers::pi, std::numbers::pi));
    const Drawn d = Draw(0, p, q, rng.Uniform(0.0, 600.0), {});
    ++since_draw;
    const long pixels = static_cast<long>(d.view.spec.width) * d.view.spec.height;
    const bool clear = d.label == RegionState::kFire ||
                       (d.counts.fire == 0 &&
                        (d.label == RegionState::kSmoke || d.counts.smoke < kClearSmokeFraction * pixels));
    int& have = summary_.test_per_class[static_cast<int>(d.label)];
    if (have >= want || !clear) continue;
    char name[32];
    std::snprintf(name, sizeof name, "t%06d.png", summary_.test_frames);
    Keep("test/" + ClassName(d.label) + "/" + name, d, -1, -1, -1, region, states[static_cast<size_t>(region)],
         "test");
    ++have;
    ++summary_.test_frames;
  }
}

void DatasetWriter::WriteManifest() const {
  records::WriteTextAtomically(dir_ / records::kManifestJsonl, manifest_);
}

DatasetSummary DatasetWriter::Finish() {
  pngs_.Finish();
  WriteManifest();
  const auto asked = [&](DatasetFormat f) { return std::find(r_.formats.begin(), r_.formats.end(), f) != r_.formats.end(); };
  if (asked(DatasetFormat::kCoco)) WriteCoco(dir_, labelled_);
  if (asked(DatasetFormat::kYolo)) WriteYolo(dir_, labelled_);
  fs::remove_all(final_dir_);
  fs::rename(dir_, final_dir_);
  finished_ = true;
  summary_.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return summary_;
}

}  // namespace

DatasetSummary WriteDataset(const DatasetRequest& r, RenderBackend& backend, const SceneBuilder& builder) {
  if (r.region_history.empty()) throw std::invalid_argument("WriteDataset: no region history");
  if (!(r.epoch_s > 0)) throw std::invalid_argument("WriteDataset: epoch_s must be positive");
  for (const auto& states : r.region_history) {
    if (static_cast<int>(states.size()) != r.map.region_count())
      throw std::invalid_argument("WriteDataset: region states do not match the map");
  }
  DatasetWriter writer(r, backend, builder);
  writer.WriteContentFrames();
  writer.WriteTestFrames();
  return writer.Finish();
}

}  // namespace uavsim::render
