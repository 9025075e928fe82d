#pragma once
// Turns an RGB-D recording (recording/recording_source.h) into a scene of a BOP dataset:
// rgb/ and depth/ images numbered from 0, scene_camera.json (cam_K and depth_scale per image),
// an empty scene_gt.json, and scene_source.json (which recording file each image came from, its
// timestamp, and what was skipped and why); camera.json and an empty models/ when the dataset
// is new. The annotation tools then open it like any BOP scene.
//
// Nothing is half-written: the scene is built in a hidden folder beside its place (or the whole
// dataset beside its root, when new) and renamed into place once complete; an error or a cancel
// removes it and leaves the dataset as it was.
//
// Choices where the issue is silent (docs/annotation.md):
//  - depth images keep their stored values; scene_camera.json's depth_scale (mm per unit) says
//    what they mean, as BOP intends (TUM's 5000 units per metre: 0.2);
//  - colour JPEGs are copied byte for byte (no second compression); other formats become PNG;
//  - with lens distortion in the calibration, colour and depth are undistorted to the same
//    camera matrix (depth by nearest neighbour, so no depths are mixed across edges): BOP and
//    every tool here assume an undistorted pinhole camera;
//  - keyframes: every n-th frame, then frames blurrier than a share of the recording's median
//    sharpness (variance of the Laplacian) dropped, then (optionally) only frames the camera
//    moved or turned enough to, tracked on the images as recorded (before undistortion: the
//    choice needs the motion roughly, not the poses).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "recording/recording_source.h"
#include "util/progress.h"

namespace lchf::recording {

struct ImportOptions {
  std::filesystem::path dataset;  // BOP root; created when it does not exist
  std::string split = "test";
  int scene_id = -1;  // -1: one more than the split's highest scene id (0 in a new split)
  // Intrinsics: a calibration file (recording/camera_calibration.h), then each of fx, fy, cx, cy
  // given here replaces the file's. Without either, the dataset's camera.json when it has one.
  std::optional<std::filesystem::path> calibration;
  std::optional<double> fx, fy, cx, cy;
  double depth_scale_mm = 1.0;  // millimetres per stored depth unit
  int every = 1;                // keep every n-th frame of the recording
  double min_sharpness = 0.0;   // drop frames below this share of the median sharpness (0: none)
  // Keyframes by camera motion: the frames are tracked (annotation/camera_tracking.h) and a
  // frame is kept when its camera moved at least this far or turned at least this much since
  // the last one kept (both 0: every frame). Frames the tracking fails on are kept.
  double min_motion_mm = 0.0, min_motion_deg = 0.0;
  bool keep_going = false;      // skip (and report) a frame that cannot be read, instead of stopping
};

struct ImportSummary {
  std::filesystem::path scene_dir;
  int scene_id = 0;
  bool new_dataset = false;
  Intrinsics intrinsics;       // as written (width and height of the images)
  std::string intrinsics_from;  // "the calibration file", "the options", "the calibration file and the options" or "camera.json"
  bool undistorted = false;
  int frames = 0;              // images written
  std::vector<std::string> skipped;  // "<name>: <why>" for frames left out (unpaired, unreadable, blurred)
};

// Throws DataError for bad input (naming the file) and std::invalid_argument for bad options;
// Cancelled when `progress` asks. In every case the dataset is left as it was.
ImportSummary importRecording(const RecordingListing& listing, const ImportOptions& options, ProgressSink* progress = nullptr);

}  // namespace lchf::recording
