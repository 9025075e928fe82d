#include "recording/recording_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "annotation/camera_tracking.h"
#include "dataset/bop_json.h"
#include "dataset/bop_layout.h"
#include "dataset/images.h"
#include "dataset/json_fields.h"
#include "recording/camera_calibration.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf::recording {
namespace fs = std::filesystem;
namespace {

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

bool isJpeg(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg";
}

void validate(const ImportOptions& o) {
  if (o.dataset.empty()) throw std::invalid_argument("dataset: give the BOP dataset to import into");
  if (o.split.empty() || o.split.find('/') != std::string::npos) throw std::invalid_argument("split: must be a folder name");
  if (o.scene_id < -1 || o.scene_id > 999999) throw std::invalid_argument("scene_id: must be 0 to 999999 (or -1: the next free)");
  if (!(o.depth_scale_mm > 0.0) || !std::isfinite(o.depth_scale_mm) || o.depth_scale_mm > 1000.0)
    throw std::invalid_argument("depth_scale_mm: must be above 0 and at most 1000 mm per unit");
  if (o.every < 1) throw std::invalid_argument("every: must be 1 or more");
  if (!(o.min_motion_mm >= 0.0) || !(o.min_motion_deg >= 0.0) || !std::isfinite(o.min_motion_mm) || !std::isfinite(o.min_motion_deg))
    throw std::invalid_argument("min_motion_mm, min_motion_deg: must be 0 or more");
  if (!(o.min_sharpness >= 0.0 && o.min_sharpness < 1.0)) throw std::invalid_argument("min_sharpness: must be 0 to below 1");
  for (const std::optional<double>* v : {&o.fx, &o.fy, &o.cx, &o.cy}) {
    if (v->has_value() && !std::isfinite(**v)) throw std::invalid_argument("intrinsics: must be finite numbers");
  }
  if ((o.fx && !(*o.fx > 0.0)) || (o.fy && !(*o.fy > 0.0))) throw std::invalid_argument("fx, fy: must be positive");
}

// The calibration, with the values given as options in place of the file's.
CameraCalibration calibrationOf(const ImportOptions& o, bool* from_dataset) {
  CameraCalibration c;
  *from_dataset = false;
  if (o.calibration) c = readCameraCalibration(*o.calibration);
  if (o.fx) c.intrinsics.fx = *o.fx;
  if (o.fy) c.intrinsics.fy = *o.fy;
  if (o.cx) c.intrinsics.cx = *o.cx;
  if (o.cy) c.intrinsics.cy = *o.cy;
  if (!o.calibration && !o.fx && !o.fy && !o.cx && !o.cy) {
    std::error_code ec;
    const fs::path camera = o.dataset / "camera.json";
    if (!fs::exists(camera, ec))
      throw std::invalid_argument("no intrinsics: give a calibration file (--intrinsics) or --fx --fy --cx --cy");
    c.intrinsics = bop::readDatasetCamera(camera).intrinsics;
    *from_dataset = true;
  }
  if (!o.calibration && (!o.fx || !o.fy || !o.cx || !o.cy) && !*from_dataset)
    throw std::invalid_argument("intrinsics: without a calibration file give all of --fx --fy --cx --cy");
  return c;
}

// Variance of the Laplacian of the grey image: high for sharp images, low for blurred ones.
double sharpness(const cv::Mat& bgr) {
  cv::Mat grey, laplacian;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, laplacian, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(laplacian, mean, stddev);
  return stddev[0] * stddev[0];
}

struct Staging {
  fs::path root;       // what is renamed into place at the end
  fs::path final_dir;  // where it goes
  fs::path scene_dir;  // the scene inside `root`
  bool done = false;
  ~Staging() {
    if (done || root.empty()) return;
    std::error_code ec;
    fs::remove_all(root, ec);
  }
};

bool isEmptyFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && fs::directory_iterator(p, ec) == fs::directory_iterator();
}

int nextSceneId(const fs::path& split_dir) {
  int next = 0;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(split_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() == 6 && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; }))
      next = std::max(next, std::stoi(name) + 1);
  }
  return next;
}

struct ReadFrame {
  cv::Mat colour, depth_mm;
};

ReadFrame readFrame(const RecordingFrame& f, double depth_scale) {
  ReadFrame out{readColourImage(f.colour), readDepthImage(f.depth, depth_scale)};
  if (out.colour.size() != out.depth_mm.size())
    throw DataError(ErrorKind::kBadImage, f.depth, "",
                    "depth is " + sizeText(out.depth_mm.cols, out.depth_mm.rows) + " but its colour image " + f.name + " is " +
                        sizeText(out.colour.cols, out.colour.rows));
  return out;
}

// Keyframes by motion: the chosen frames tracked, and a frame kept when its camera moved or
// turned enough since the last one kept. Frames that cannot be read stay (the import reports
// them); frames the tracking fails on stay too (no motion to judge them by). The frames kept are
// handed back in `read` (by listing index), so that the import does not read them again.
std::vector<size_t> keyframesByMotion(const RecordingListing& listing, const std::vector<size_t>& chosen, const Intrinsics& k,
                                      const ImportOptions& o, ProgressSink* progress, std::vector<std::string>* skipped,
                                      std::map<size_t, ReadFrame>* read) {
  std::vector<annotation::TrackingFrame> frames;
  std::vector<size_t> readable;
  for (size_t n : chosen) {
    reportProgress(progress, "reading frames for the keyframes", static_cast<long>(frames.size()), static_cast<long>(chosen.size()));
    try {
      ReadFrame f = readFrame(listing.frames[n], o.depth_scale_mm);
      Intrinsics frame_k = k;
      frame_k.width = f.colour.cols, frame_k.height = f.colour.rows;
      frames.push_back({static_cast<int>(frames.size()), std::move(f.colour), std::move(f.depth_mm), frame_k});
      readable.push_back(n);
    } catch (const DataError&) {
      // reported when the import reads it again
    }
  }
  if (frames.size() < 2) return chosen;
  const annotation::TrackingResult tracked = annotation::trackCameras(frames, 0, {}, {}, progress);
  std::vector<size_t> kept;
  std::optional<Rigid3d> last;
  for (size_t f = 0; f < frames.size(); ++f) {
    const auto it = tracked.world_from_cam.find(static_cast<int>(f));
    if (it == tracked.world_from_cam.end()) {
      kept.push_back(readable[f]);
      continue;
    }
    if (last) {
      const Rigid3d motion = last->inverse() * it->second;
      const bool moved = (o.min_motion_mm > 0.0 && motion.translation.norm() >= o.min_motion_mm) ||
                         (o.min_motion_deg > 0.0 && Eigen::AngleAxisd(motion.rotation).angle() * 180.0 / M_PI >= o.min_motion_deg);
      if (!moved) {
        skipped->push_back(listing.frames[readable[f]].name + ": the camera moved too little since the last keyframe");
        continue;
      }
    }
    kept.push_back(readable[f]);
    last = it->second;
  }
  for (size_t f = 0; f < frames.size(); ++f) {
    if (std::binary_search(kept.begin(), kept.end(), readable[f]))
      (*read)[readable[f]] = {std::move(frames[f].colour), std::move(frames[f].depth_mm)};
  }
  // The unreadable ones, in their places, for the import to report.
  for (size_t n : chosen) {
    if (std::find(readable.begin(), readable.end(), n) == readable.end()) kept.push_back(n);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace

ImportSummary importRecording(const RecordingListing& listing, const ImportOptions& options, ProgressSink* progress) {
  validate(options);
  if (listing.frames.empty()) throw std::invalid_argument("the recording has no frames");
  std::error_code ec;
  ImportSummary summary;
  summary.skipped = listing.unpaired;
  const bool dataset_exists = fs::exists(options.dataset, ec) && !isEmptyFolder(options.dataset);
  if (dataset_exists && !fs::exists(options.dataset / "models" / "models_info.json", ec))
    throw DataError(ErrorKind::kMissingFile, options.dataset / "models" / "models_info.json", "",
                    "the folder is not empty and not a BOP dataset (no models/models_info.json)");
  summary.new_dataset = !dataset_exists;
  bool intrinsics_from_dataset = false;
  CameraCalibration calibration = calibrationOf(options, &intrinsics_from_dataset);
  const fs::path split_dir = options.dataset / options.split;
  summary.scene_id = options.scene_id >= 0 ? options.scene_id : nextSceneId(split_dir);
  const fs::path scene_dir = split_dir / bop::id6(summary.scene_id);
  if (fs::exists(scene_dir, ec))
    throw DataError(ErrorKind::kInvalidValue, scene_dir, "", "the scene exists already: import into another scene id");

  Staging staging;
  if (summary.new_dataset) {
    staging.root = options.dataset.parent_path() / ("." + options.dataset.filename().string() + ".import-partial");
    staging.final_dir = options.dataset;
    staging.scene_dir = staging.root / options.split / bop::id6(summary.scene_id);
  } else {
    staging.root = split_dir / ("." + bop::id6(summary.scene_id) + ".import-partial");
    staging.final_dir = scene_dir;
    staging.scene_dir = staging.root;
  }
  fs::remove_all(staging.root, ec);  // left by a crash
  fs::create_directories(staging.scene_dir, ec);
  if (ec) throw DataError(ErrorKind::kWriteFailed, staging.scene_dir, "", ec.message());

  // The frames to import: every n-th, then the sharp enough (which needs all their colours).
  std::vector<size_t> chosen;
  for (size_t i = 0; i < listing.frames.size(); i += static_cast<size_t>(options.every)) chosen.push_back(i);
  const long steps = static_cast<long>(chosen.size()) * (options.min_sharpness > 0.0 ? 2 : 1);
  long step = 0;
  if (options.min_sharpness > 0.0) {
    std::vector<double> sharp(chosen.size(), -1.0);
    for (size_t n = 0; n < chosen.size(); ++n) {
      reportProgress(progress, "judging sharpness", step++, steps);
      try {
        sharp[n] = sharpness(readColourImage(listing.frames[chosen[n]].colour));
      } catch (const DataError&) {
        if (!options.keep_going) throw;  // reported as skipped below, when read again
      }
    }
    std::vector<double> known;
    for (double s : sharp) {
      if (s >= 0.0) known.push_back(s);
    }
    if (!known.empty()) {
      std::nth_element(known.begin(), known.begin() + known.size() / 2, known.end());
      const double floor = options.min_sharpness * known[known.size() / 2];
      std::vector<size_t> kept;
      for (size_t n = 0; n < chosen.size(); ++n) {
        if (sharp[n] < 0.0 || sharp[n] >= floor) kept.push_back(chosen[n]);
        else summary.skipped.push_back(listing.frames[chosen[n]].name + ": blurred (sharpness below " +
                                       std::to_string(options.min_sharpness) + " of the median)");
      }
      chosen = std::move(kept);
    }
  }
  std::map<size_t, ReadFrame> read;  // frames read already (by listing index)
  if (options.min_motion_mm > 0.0 || options.min_motion_deg > 0.0)
    chosen = keyframesByMotion(listing, chosen, calibration.intrinsics, options, progress, &summary.skipped, &read);

  SceneCameras cameras;
  nlohmann::json sources = nlohmann::json::object();
  cv::Mat map_x, map_y;  // undistortion, built for the first frame's size
  int width = 0, height = 0;
  for (size_t n = 0; n < chosen.size(); ++n) {
    reportProgress(progress, "importing frames", step++, steps);
    const RecordingFrame& f = listing.frames[chosen[n]];
    ReadFrame frame;
    try {
      if (auto it = read.find(chosen[n]); it != read.end()) {
        frame = std::move(it->second);
        read.erase(it);
      } else {
        frame = readFrame(f, options.depth_scale_mm);
      }
      if (width > 0 && (frame.colour.cols != width || frame.colour.rows != height))
        throw DataError(ErrorKind::kBadImage, f.colour, "",
                        "is " + sizeText(frame.colour.cols, frame.colour.rows) + ", the frames before it " + sizeText(width, height));
    } catch (const DataError& e) {
      if (!options.keep_going) throw;
      summary.skipped.push_back(f.name + ": " + e.what());
      continue;
    }
    if (width == 0) {
      width = frame.colour.cols, height = frame.colour.rows;
      Intrinsics& k = calibration.intrinsics;
      if (k.width > 0 && (k.width != width || k.height != height))
        throw DataError(ErrorKind::kBadImage, options.calibration ? *options.calibration : options.dataset / "camera.json", "",
                        "the calibration is for " + sizeText(k.width, k.height) + " images, the recording's are " +
                            sizeText(width, height));
      k.width = width, k.height = height;
      if (calibration.hasDistortion()) {
        const cv::Matx33d camera(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
        cv::initUndistortRectifyMap(camera, calibration.distortion, cv::noArray(), camera, cv::Size(width, height), CV_32FC1,
                                    map_x, map_y);
        summary.undistorted = true;
      }
    }
    const int im_id = static_cast<int>(cameras.size());
    const bop::SceneLayout layout{staging.scene_dir};
    if (summary.undistorted) {
      cv::Mat colour, depth;
      cv::remap(frame.colour, colour, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
      cv::remap(frame.depth_mm, depth, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
      frame.colour = colour, frame.depth_mm = depth;
    }
    fs::path colour_out;
    if (isJpeg(f.colour) && !summary.undistorted) {
      colour_out = layout.rgbJpg(im_id);
      writeFileAtomically(colour_out, readFile(f.colour));
    } else {
      colour_out = layout.rgbPng(im_id);
      writeColourImage(colour_out, frame.colour);
    }
    writeDepthImage(layout.depth(im_id), frame.depth_mm, options.depth_scale_mm);
    SceneCamera camera;
    camera.intrinsics = calibration.intrinsics;
    camera.depth_scale = options.depth_scale_mm;
    cameras[im_id] = camera;
    nlohmann::json source = {{"colour", f.colour.string()}, {"depth", f.depth.string()}};
    if (f.timestamp) source["timestamp"] = *f.timestamp;
    sources[std::to_string(im_id)] = source;
  }
  if (cameras.empty()) throw DataError(ErrorKind::kBadImage, listing.frames.front().colour, "", "no frame of the recording could be imported");
  reportProgress(progress, "importing frames", steps, steps);
  const bop::SceneLayout layout{staging.scene_dir};
  bop::writeSceneCameras(layout.sceneCamera(), cameras);
  bop::writeSceneGt(layout.sceneGt(), {});
  json_fields::writeJsonAtomically(staging.scene_dir / "scene_source.json",
                                   {{"layout", listing.layout},
                                    {"undistorted", summary.undistorted},
                                    {"frames", sources},
                                    {"skipped", summary.skipped}});
  if (summary.new_dataset) {
    bop::writeDatasetCamera(staging.root / "camera.json", {calibration.intrinsics, options.depth_scale_mm});
    bop::writeModelsInfo(staging.root / "models" / "models_info.json", {});
  }
  // Into place in one step (an empty folder where a new dataset goes is replaced).
  if (summary.new_dataset && isEmptyFolder(staging.final_dir)) fs::remove(staging.final_dir, ec);
  fs::rename(staging.root, staging.final_dir, ec);
  if (ec) throw DataError(ErrorKind::kWriteFailed, staging.final_dir, "", "cannot move the imported scene into place: " + ec.message());
  staging.done = true;
  summary.scene_dir = scene_dir;
  summary.intrinsics = calibration.intrinsics;
  summary.frames = static_cast<int>(cameras.size());
  const bool any_option = options.fx || options.fy || options.cx || options.cy;
  summary.intrinsics_from = intrinsics_from_dataset ? "camera.json"
                            : !options.calibration ? "the options"
                            : any_option           ? "the calibration file and the options"
                                                   : "the calibration file";
  return summary;
}

}  // namespace lchf::recording
