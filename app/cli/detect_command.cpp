// `lchf detect`: runs one or more forests on the frames of a dataset and writes BOP results.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/results_csv.h"
#include "lchf/detect_frame.h"
#include "lchf/detector_presets.h"
#include "lchf/forest_io.h"
#include "lchf/trace_io.h"
#include "progress_bar.h"
#include "util/error.h"

namespace lchf::cli {
namespace {

struct DetectOptions {
  std::string dataset, out, trace_dir;
  std::vector<std::string> forests;
  std::vector<int> scenes;      // empty: all
  std::vector<int> image_ids;   // empty: all
  int max_frames = 0;           // per scene; 0: all
  int frame_step = 1;
  bool all_hypotheses = false;  // write invalid hypotheses too
  bool keep_going = false;      // a frame that cannot be read is reported and skipped
  detector::DetectorOptions detector;
};

int runDetect(DetectOptions& o) {
  o.detector.keep_trace = !o.trace_dir.empty();
  if (std::string e = o.detector.validate(); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return 2;
  }
  const auto dataset = Dataset::open(o.dataset);
  std::vector<std::shared_ptr<const detector::Forest>> forests;
  for (const std::string& f : o.forests) forests.push_back(std::make_shared<detector::Forest>(detector::loadForest(f)));
  // The mesh for rotation verification, from the dataset's models when it has the object.
  const detector::ModelLookup models = [&](int obj_id) {
    return dataset->modelsInfo().count(obj_id) ? dataset->model(obj_id) : nullptr;
  };
  std::vector<std::pair<int, int>> frames;
  for (int scene_id : o.scenes.empty() ? dataset->sceneIds() : o.scenes) {
    const auto ids = dataset->scene(scene_id)->imageIds();
    int taken = 0;
    for (size_t i = 0; i < ids.size(); i += o.frame_step) {
      if (!o.image_ids.empty() && std::find(o.image_ids.begin(), o.image_ids.end(), ids[i]) == o.image_ids.end()) continue;
      if (o.max_frames > 0 && taken++ >= o.max_frames) break;
      frames.emplace_back(scene_id, ids[i]);
    }
  }
  std::vector<ResultRow> rows;
  ProgressBar progress;
  std::vector<double> times;
  size_t skipped = 0;
  try {
    progress.report("detecting", 0, static_cast<long>(frames.size()));  // at once, not after the first frame
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto [scene_id, im_id] = frames[f];
      Frame frame;
      try {
        frame = dataset->loadFrame(scene_id, im_id);
      } catch (const DataError& e) {
        // One bad frame does not throw away the work before it: with --keep-going it is
        // skipped; without, the run stops here and the frames done are written.
        if (!o.keep_going) {
          std::fprintf(stderr, "\nerror: %s\nstopped at scene %d image %d; writing the results of the %zu frames done "
                               "(--keep-going skips such frames)\n", e.what(), scene_id, im_id, times.size());
          writeResultsCsv(o.out, rows);
          return 2;
        }
        std::fprintf(stderr, "\nskipping scene %d image %d: %s\n", scene_id, im_id, e.what());
        ++skipped;
        continue;
      }
      if (!frame.hasDepth()) {
        std::fprintf(stderr, "\nskipping scene %d image %d: no depth\n", scene_id, im_id);
        continue;
      }
      // Ctrl+C stops within the frame, between its objects and rounds, not only between frames.
      CancellationOf cancellation(&progress);
      const detector::FrameDetection detection = detector::detectInFrame(forests, frame, o.detector, models, &cancellation);
      // The BOP convention: the time column is the whole image's time for all objects.
      times.push_back(detection.seconds);
      for (const detector::ObjectDetection& object : detection.objects) {
        for (const auto& h : object.result.hypotheses) {
          if (h.valid || o.all_hypotheses) rows.push_back({scene_id, im_id, h.obj_id, h.score, h.cam_from_model, detection.seconds});
        }
        if (!o.trace_dir.empty()) {
          char name[64];
          std::snprintf(name, sizeof name, "%06d_%06d_obj%06d", scene_id, im_id, object.obj_id);
          detector::writeTrace(std::filesystem::path(o.trace_dir) / name, object.result, frame.colour);
        }
      }
      progress.report("detecting", static_cast<long>(f + 1), static_cast<long>(frames.size()));
    }
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled after %zu frames; writing their results\n", times.size());
  }
  writeResultsCsv(o.out, rows);
  std::sort(times.begin(), times.end());
  std::printf("\n%zu frames, %zu detections written to %s; median %.3f s per frame\n", times.size(), rows.size(),
              o.out.c_str(), times.empty() ? 0.0 : times[times.size() / 2]);
  if (skipped > 0) std::printf("%zu frame(s) skipped: they could not be read (see above)\n", skipped);
  return 0;
}

}  // namespace

std::function<int()> addDetectCommand(CLI::App& app) {
  auto o = std::make_shared<DetectOptions>();
  CLI::App* cmd = app.add_subcommand("detect", "Detect objects with trained forests and write a BOP results CSV");
  cmd->add_option("--dataset", o->dataset, "BOP dataset")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--forest", o->forests, "forest file(s), one per object")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "results CSV (scene_id,im_id,obj_id,score,R,t,time)")->required();
  // Defined before every detector option: CLI11 runs the callbacks in the order the options
  // are defined, so a preset sets its values first and any option given beside it wins.
  std::string presets_help = "a named configuration, set before the options below (which override it):";
  for (const std::string& name : detector::detectorPresetNames()) {
    presets_help += "\n  " + name + ": " + detector::detectorPresetSummary(name);
  }
  presets_help += "\nDefault: accurate, the best configuration measured on real-like data (see docs/results/real-like).";
  cmd->add_option_function<std::string>(
         "--preset", [o](const std::string& name) { o->detector = detector::detectorPreset(name); }, presets_help)
      ->check(CLI::IsMember(detector::detectorPresetNames()));
  cmd->add_option("--scenes", o->scenes, "scene ids to run (default: all)");
  cmd->add_option("--image-ids", o->image_ids,
                  "only these image ids of each scene (default: all; e.g. to keep a dataset's training frames out)");
  cmd->add_option("--frames", o->max_frames, "at most this many frames per scene (0: all)")->capture_default_str();
  cmd->add_option("--frame-step", o->frame_step, "use every n-th frame")->capture_default_str();
  cmd->add_option("--iterations", o->detector.iterations, "latent-class iterations (0-20)")->capture_default_str();
  cmd->add_option("--hypotheses", o->detector.max_hypotheses, "vote peaks per object")->capture_default_str();
  cmd->add_option("--min-score", o->detector.min_score, "score a hypothesis needs to be valid")->capture_default_str();
  cmd->add_option("--stride", o->detector.stride_px, "patch stride in pixels")->capture_default_str();
  cmd->add_option("--trees-per-iteration", o->detector.trees_per_iteration, "0: alternate halves (co-training); k: bagging of k trees")->capture_default_str();
  cmd->add_option("--update-rate", o->detector.foreground_update_rate, "damping of the p_fg update (1: the paper's Eq. 9)")->capture_default_str();
  cmd->add_option("--in-plane-search", o->detector.in_plane_search,
                  "also match the templates turned by 360/n degrees about the viewing ray (1, 2, 4 or 8; 1: the paper's "
                  "detector; 8 finds objects at any in-plane rotation at about 3x the time)")
      ->capture_default_str();
  cmd->add_option("--verify", o->detector.verify_rotations, "rotation modes verified against the depth by rendering (0: the paper's single mode)")->capture_default_str();
  cmd->add_option("--pose-search", o->detector.pose_search, "with --verify: poses found by a depth search around each peak that join the candidates (0: off)")->capture_default_str();
  cmd->add_option("--axis-turns", o->detector.axis_turns,
                  "with --verify: for an object that is nearly a surface of revolution (a cup), the chosen pose turned "
                  "about its axis in n steps joins the candidates (0: off)")
      ->capture_default_str();
  cmd->add_flag("--no-quarter-turns", [o](int64_t) { o->detector.quarter_turns = false; },
                "with --verify: do not try the chosen pose's quarter turns about the model's principal axes");
  cmd->add_option("--explain-away", o->detector.explain_away_passes,
                  "with --verify: passes in which the patches on pixels the valid hypotheses explain stop voting and "
                  "the remaining votes' peaks are verified too (0: off)")
      ->capture_default_str();
  cmd->add_option("--min-verification", o->detector.min_verification, "with --verify: verification score a hypothesis needs to be valid")->capture_default_str();
  cmd->add_flag("--no-silhouette-scoring", [o](int64_t) { o->detector.silhouette_scoring = false; },
                "with --verify: do not score hypotheses by how much their silhouette stands out of the measured depth "
                "and how much of them the depth confirms");
  cmd->add_option("--min-silhouette-contrast", o->detector.min_silhouette_contrast,
                  "with silhouette scoring: share of the measured pixels just outside a valid hypothesis' silhouette "
                  "that must lie behind it (0: any)")->capture_default_str();
  cmd->add_option("--render-cell", o->detector.render_cell,
                  "with --verify: the verification renders the mesh with its vertices clustered in cells of this "
                  "fraction of the diameter (0: the full mesh)")->capture_default_str();
  cmd->add_flag("--verify-iterations", o->detector.verify_iterations,
                "with --verify: verify in every iteration, so only verified hypotheses label foreground (about 5x slower)");
  cmd->add_flag("--no-background-prior", [o](int64_t) { o->detector.background_prior = false; },
                "start every leaf at p_fg = 1 and ignore colour (the paper) instead of the forest's background and colour priors");
  cmd->add_flag("--icp", o->detector.icp_refine, "refine final hypotheses with ICP on their masked scene points");
  cmd->add_flag("--all-hypotheses", o->all_hypotheses, "also write hypotheses below --min-score");
  cmd->add_flag("--keep-going", o->keep_going,
                "report and skip a frame that cannot be read (missing, corrupt or of another size) instead of stopping "
                "there (the results of the frames done are written either way)");
  cmd->add_option("--trace", o->trace_dir, "write the per-iteration trace (images + JSON) here");
  cmd->add_option("--seed", o->detector.seed, "random seed (bagging)")->capture_default_str();
  return [cmd, o]() { return cmd->parsed() ? runDetect(*o) : -1; };
}

}  // namespace lchf::cli
