// `lchf import`: an RGB-D recording (TUM RGB-D lists, paired colour/depth folders, or one pair)
// into a new scene of a BOP dataset (recording/recording_import.h).
#include <cstdio>
#include <memory>

#include "commands.h"
#include "progress_bar.h"
#include "recording/recording_import.h"

namespace lchf::cli {
namespace {

struct ImportCommandOptions {
  std::vector<std::string> sources;
  recording::ImportOptions import;
  std::string calibration;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double max_time_difference = 0.02;
  bool quiet = false;
};

int runImport(ImportCommandOptions& o) {
  if (!o.calibration.empty()) o.import.calibration = o.calibration;
  // CLI11 leaves unset doubles at 0, which no camera has: 0 means "not given".
  if (o.fx != 0) o.import.fx = o.fx;
  if (o.fy != 0) o.import.fy = o.fy;
  if (o.cx != 0) o.import.cx = o.cx;
  if (o.cy != 0) o.import.cy = o.cy;
  std::vector<std::filesystem::path> sources(o.sources.begin(), o.sources.end());
  recording::ListingOptions listing_options;
  listing_options.max_time_difference_s = o.max_time_difference;
  const recording::RecordingListing listing = recording::listRecording(sources, listing_options);
  std::printf("%s recording: %zu frame(s) with colour and depth, %zu image(s) without a partner\n", listing.layout.c_str(),
              listing.frames.size(), listing.unpaired.size());
  ProgressBar progress;
  recording::ImportSummary summary;
  try {
    summary = recording::importRecording(listing, o.import, &progress);
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled: nothing was written, the dataset is as it was\n");
    return 130;
  }
  const Intrinsics& k = summary.intrinsics;
  std::printf("wrote %s%s: %d frame(s) %dx%d, fx %.2f fy %.2f cx %.2f cy %.2f (from %s)%s\n", summary.scene_dir.c_str(),
              summary.new_dataset ? " (a new dataset)" : "", summary.frames, k.width, k.height, k.fx, k.fy, k.cx, k.cy,
              summary.intrinsics_from.c_str(), summary.undistorted ? ", undistorted" : "");
  if (!summary.skipped.empty()) {
    std::printf("left out %zu image(s) (listed in scene_source.json):\n", summary.skipped.size());
    const size_t shown = o.quiet ? 0 : std::min<size_t>(summary.skipped.size(), 10);
    for (size_t i = 0; i < shown; ++i) std::printf("  %s\n", summary.skipped[i].c_str());
    if (shown < summary.skipped.size()) std::printf("  ... and %zu more\n", summary.skipped.size() - shown);
  }
  std::printf("next: lchf track --dataset %s --scene %d\n", o.import.dataset.c_str(), summary.scene_id);
  return 0;
}

}  // namespace

std::function<int()> addImportCommand(CLI::App& app) {
  auto o = std::make_shared<ImportCommandOptions>();
  CLI::App* cmd = app.add_subcommand("import", "Import an RGB-D recording as a new scene of a BOP dataset");
  cmd->add_option("sources", o->sources,
                  "a recording folder (TUM RGB-D: rgb.txt and depth.txt; or color/ (rgb/) and depth/ with matching "
                  "names), or a colour file and a depth file")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--out", o->import.dataset, "the BOP dataset to add the scene to (created when it does not exist)")->required();
  cmd->add_option("--scene", o->import.scene_id, "scene id (default: one more than the highest)")->check(CLI::Range(0, 999999));
  cmd->add_option("--split", o->import.split, "split folder")->capture_default_str();
  cmd->add_option("--intrinsics", o->calibration,
                  "calibration file: OpenCV FileStorage (camera_matrix, distortion_coefficients, image_width, "
                  "image_height) or ROS camera_info YAML; with lens distortion the images are undistorted")
      ->check(CLI::ExistingFile);
  cmd->add_option("--fx", o->fx, "focal length in pixels (replaces the calibration file's)")->check(CLI::PositiveNumber);
  cmd->add_option("--fy", o->fy, "focal length in pixels")->check(CLI::PositiveNumber);
  cmd->add_option("--cx", o->cx, "principal point in pixels");
  cmd->add_option("--cy", o->cy, "principal point in pixels");
  cmd->add_option("--depth-scale", o->import.depth_scale_mm,
                  "millimetres per stored depth unit (1 for millimetre PNGs; TUM's 5000 per metre is 0.2)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--every", o->import.every, "keep every n-th frame")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--min-sharpness", o->import.min_sharpness,
                  "drop frames whose sharpness (variance of the Laplacian) is below this share of the recording's "
                  "median, e.g. 0.5 (default 0: keep all)")
      ->check(CLI::Range(0.0, 0.99));
  cmd->add_option("--min-motion", o->import.min_motion_mm,
                  "keyframes by camera motion: track the frames and keep one when the camera moved this many mm since "
                  "the last kept (default 0: off)")
      ->check(CLI::Range(0.0, 10000.0));
  cmd->add_option("--min-turn", o->import.min_motion_deg,
                  "keyframes by camera motion: ... or turned this many degrees (default 0: off)")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--max-time-difference", o->max_time_difference, "TUM: seconds between a colour and a depth image that still pair")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--keep-going", o->import.keep_going, "report and skip a frame that cannot be read, instead of stopping");
  cmd->add_flag("--quiet", o->quiet, "do not list the images left out");
  return [cmd, o]() { return cmd->parsed() ? runImport(*o) : -1; };
}

}  // namespace lchf::cli
