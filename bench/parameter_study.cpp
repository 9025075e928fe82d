// parameter_study: the paper's parameter studies (Sec. 4.1, Fig. 8-11) on a generated set, in
// one run: F1 against the patch size (1/3 .. 1 of the object), the number of trees (1 .. 10),
// the number of latent-class iterations (0 .. 20) and the trees drawn per bagging round. Every
// point trains or detects for real (`trainObjectForest`, `detectInFrame`, `eval::evaluate`,
// the paths of `lchf train`, `lchf detect` and `lchf eval`); each study is written as a chart
// and a table to OUT (docs/results/studies by default through `make studies`).
//
// Usage: parameter_study [OUT_DIR] [WORK_DIR]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dataset/dataset.h"
#include "dataset/frame_job.h"
#include <stdexcept>
#include "dataset/results_csv.h"
#include "eval/evaluate.h"
#include "eval/plots.h"
#include "lchf/detect_frame.h"
#include "lchf/forest_io.h"
#include "lchf/train_object.h"
#include "synth/scene_generator.h"

namespace fs = std::filesystem;
using namespace lchf;

namespace {

// The set: a household table with the joystick and the camera (two instances each), clutter
// and an occluder; the objects on which the detector finds something, so the curves say more
// than the bin-picking set's near-zero F1 would (docs/results/bin-picking).
const std::vector<int> kObjects = {4, 5};

synth::SceneGeneratorOptions setOptions() {
  synth::SceneGeneratorOptions o;
  o.object_ids = kObjects;
  o.instances_per_object = 2;
  o.distractors = 4;
  o.scenes = 2;
  o.frames_per_scene = 4;
  o.seed = 21;
  return o;
}

struct Point {
  double x;
  std::string label;
  std::map<int, double> f1;  // per object
  double mean_f1 = 0.0;
  double median_frame_s = 0.0;
  // Over both objects, at each object's best threshold: what the verification and ICP rows of
  // the "beyond the paper" table compare.
  double precision = 0.0, recall = 0.0, mean_tp_error_mm = 0.0;
};

struct Study {
  std::string name, title, x_label;
  std::vector<Point> points;
};

class Runner {
 public:
  Runner(fs::path work) : work_(std::move(work)) {
    if (!fs::exists(work_ / "set" / "models" / "models_info.json")) synth::generateDataset(work_ / "set", setOptions());
    dataset_ = Dataset::open(work_ / "set");
    frames_ = selectFrames(*dataset_, {});
  }

  // A 10-tree forest of an object at a patch fraction, trained once and kept in WORK.
  std::shared_ptr<const detector::Forest> forest(int obj_id, double fraction) {
    char name[64];
    std::snprintf(name, sizeof name, "obj%d_patch%.3f.lchf", obj_id, fraction);
    const fs::path file = work_ / name;
    if (!fs::exists(file)) {
      detector::TrainRequest request;
      request.obj_id = obj_id;
      request.patch_fraction = fraction;
      const auto start = std::chrono::steady_clock::now();
      detector::saveForest(file, detector::trainObjectForest(*dataset_->model(obj_id), request));
      std::printf("  trained obj %d, patch %.2f: %.1f s\n", obj_id, fraction,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return std::make_shared<detector::Forest>(detector::loadForest(file));
  }

  // Detects every frame with the given forests and options and evaluates (k_m 0.15, all images).
  Point measure(double x, const std::string& label, const std::vector<std::shared_ptr<const detector::Forest>>& forests,
                const detector::DetectorOptions& options) {
    const detector::ModelLookup models = [&](int obj_id) { return dataset_->model(obj_id); };
    std::vector<ResultRow> rows;
    std::vector<double> times;
    const std::vector<detector::DetectorModel> objects = detector::prepareDetectorModels(forests, models, options);
    const FrameJobSummary summary = runFrameJob(*dataset_, frames_, {}, nullptr, [&](const Frame& frame, ProgressSink*) {
      const auto detection = detector::detectInFrame(objects, frame, options);
      times.push_back(detection.seconds);
      for (const auto& object : detection.objects) {
        for (const auto& h : object.result.hypotheses) {
          if (h.valid) rows.push_back({frame.scene_id, frame.im_id, h.obj_id, h.score, h.cam_from_model, detection.seconds});
        }
      }
    });
    // Our own generated set: a frame that cannot be read is a broken work folder, not data.
    if (!summary.complete() || !summary.skipped.empty())
      throw std::runtime_error("the study's frames in " + (work_ / "set").string() + " are incomplete: " +
                               (summary.stopped.empty() ? summary.skipped.front() : summary.stopped));
    const eval::EvaluationReport report = eval::evaluate(*dataset_, rows, eval::MatchOptions{}, true);
    Point p{x, label, {}, report.meanF1(), 0.0};
    int tps = 0;
    for (const auto& [obj_id, object] : report.objects) {
      p.f1[obj_id] = object.pr.best_f1;
      p.precision += object.pr.precision_at_best / report.objects.size();
      p.recall += object.pr.recall_at_best / report.objects.size();
      p.mean_tp_error_mm += object.mean_tp_error_mm * object.true_positives_at_best;
      tps += object.true_positives_at_best;
    }
    if (tps > 0) p.mean_tp_error_mm /= tps;
    std::sort(times.begin(), times.end());
    p.median_frame_s = times.empty() ? 0.0 : times[times.size() / 2];
    std::printf("  %-28s mean F1 %.3f", label.c_str(), p.mean_f1);
    for (const auto& [obj_id, f1] : p.f1) std::printf("  obj %d %.3f", obj_id, f1);
    std::printf("  %.2f s/frame\n", p.median_frame_s);
    std::fflush(stdout);
    return p;
  }

  std::vector<std::shared_ptr<const detector::Forest>> forests(double fraction, int trees = 10) {
    std::vector<std::shared_ptr<const detector::Forest>> out;
    for (int obj_id : kObjects) {
      auto full = forest(obj_id, fraction);
      if (trees >= static_cast<int>(full->trees.size())) {
        out.push_back(full);
        continue;
      }
      auto first = std::make_shared<detector::Forest>(*full);  // the first n trees
      first->trees.resize(static_cast<size_t>(trees));
      out.push_back(first);
    }
    return out;
  }

  size_t frames() const { return frames_.size(); }

 private:
  fs::path work_;
  std::shared_ptr<Dataset> dataset_;
  std::vector<FrameRef> frames_;  // every frame of the study set
};

void write(const Study& study, const fs::path& out, std::ostream& markdown, std::ostream& csv) {
  std::vector<double> ticks;
  std::vector<std::string> labels;
  std::vector<eval::LineSeries> series{{"mean", {}}};
  for (int obj_id : kObjects) series.push_back({"obj " + std::to_string(obj_id), {}});
  markdown << "\n### " << study.title << "\n\n![" << study.title << "](" << study.name << ".png)\n\n| " << study.x_label
           << " | mean F1 |";
  for (int obj_id : kObjects) markdown << " obj " << obj_id << " F1 |";
  markdown << " s / frame |\n|---|---|";
  for (size_t i = 0; i < kObjects.size(); ++i) markdown << "---|";
  markdown << "---|\n";
  char buffer[64];
  for (const Point& p : study.points) {
    ticks.push_back(p.x);
    labels.push_back(p.label);
    series[0].points.push_back({p.x, p.mean_f1});
    std::snprintf(buffer, sizeof buffer, "| %s | %.3f |", p.label.c_str(), p.mean_f1);
    markdown << buffer;
    csv << study.name << ',' << p.label << ',' << p.mean_f1;
    for (size_t k = 0; k < kObjects.size(); ++k) {
      const double f1 = p.f1.count(kObjects[k]) ? p.f1.at(kObjects[k]) : 0.0;
      series[k + 1].points.push_back({p.x, f1});
      std::snprintf(buffer, sizeof buffer, " %.3f |", f1);
      markdown << buffer;
      csv << ',' << f1;
    }
    std::snprintf(buffer, sizeof buffer, " %.2f |\n", p.median_frame_s);
    markdown << buffer;
    csv << ',' << p.median_frame_s << '\n';
  }
  cv::imwrite((out / (study.name + ".png")).string(), eval::drawLineChart(study.title, study.x_label, ticks, labels, series));
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path out = argc > 1 ? argv[1] : "docs/results/studies";
  const fs::path work = argc > 2 ? argv[2] : "build/study";
  fs::create_directories(out);
  fs::create_directories(work);
  const auto started = std::chrono::steady_clock::now();
  Runner runner(work);
  std::printf("parameter_study: objects 4 (joystick) and 5 (camera), %zu generated frames (seed 21)\n", runner.frames());
  detector::DetectorOptions defaults;  // 10 iterations, co-training halves, damped update 0.5
  defaults.keep_trace = false;
  std::vector<Study> studies;

  Study patch{"patch_size", "F1 against the patch size", "patch side / object size", {}};
  std::printf("patch size (10 trees, 10 iterations):\n");
  const std::vector<std::pair<double, std::string>> fractions = {{1.0 / 3, "1/3"}, {0.5, "1/2"}, {2.0 / 3, "2/3"}, {0.8, "4/5"}, {1.0, "1"}};
  for (const auto& [fraction, label] : fractions) patch.points.push_back(runner.measure(fraction, label, runner.forests(fraction), defaults));
  studies.push_back(patch);

  Study trees{"trees", "F1 against the number of trees", "trees", {}};
  std::printf("trees (2/3 patch, 10 iterations; the first n trees of the forest):\n");
  for (int n : {1, 2, 4, 6, 8, 10}) trees.points.push_back(runner.measure(n, std::to_string(n), runner.forests(2.0 / 3, n), defaults));
  studies.push_back(trees);

  Study iterations{"iterations", "F1 against the latent-class iterations", "iterations", {}};
  std::printf("iterations (10 trees, 2/3 patch):\n");
  for (int n : {0, 1, 2, 5, 10, 15, 20}) {
    detector::DetectorOptions o = defaults;
    o.latent.iterations = n;
    iterations.points.push_back(runner.measure(n, std::to_string(n), runner.forests(2.0 / 3), o));
  }
  studies.push_back(iterations);

  Study bagging{"bagging", "F1 against the trees drawn per bagging round", "trees per round (0: halves)", {}};
  std::printf("trees per bagging round (10 trees, 2/3 patch, 10 iterations):\n");
  for (int n : {0, 1, 2, 4, 6, 8}) {
    detector::DetectorOptions o = defaults;
    o.latent.trees_per_iteration = n;
    bagging.points.push_back(runner.measure(n, n == 0 ? "halves" : std::to_string(n), runner.forests(2.0 / 3), o));
  }
  studies.push_back(bagging);

  // Beyond the paper: what the rendering verification and the ICP on the mask do.
  std::printf("verification and ICP (10 trees, 2/3 patch, 10 iterations):\n");
  std::vector<Point> stages;
  const struct {
    const char* name;
    int verify;
    bool icp;
  } variants[] = {{"votes only (the paper)", 0, false}, {"+ verification", 5, false}, {"+ ICP", 0, true},
                  {"+ verification + ICP", 5, true}};
  for (const auto& v : variants) {
    detector::DetectorOptions o = defaults;
    o.verification.verify_rotations = v.verify;
    o.icp_refine = v.icp;
    stages.push_back(runner.measure(0, v.name, runner.forests(2.0 / 3), o));
  }

  std::ofstream markdown(out / "studies.md"), csv(out / "studies.csv");
  markdown << "# Parameter studies\n\nGenerated by `make studies` (bench/parameter_study.cpp): objects 4 (joystick) and 5 "
              "(camera), two instances each on a table with clutter, "
           << runner.frames()
           << " frames (2 scenes, seed 21). F1 at the best score threshold, ADD/ADI <= 0.15 x diameter, every image "
              "with ground truth counted. Unless varied: 10 trees, patch 2/3, 10 iterations, co-training halves, "
              "update rate 0.5, rotation verification.\n";
  csv << "study,value,mean_f1";
  for (int obj_id : kObjects) csv << ",f1_obj" << obj_id;
  csv << ",median_s_per_frame\n";
  for (const Study& s : studies) write(s, out, markdown, csv);
  markdown << "\n### Beyond the paper: rendering verification and ICP\n\n| final stage | mean F1 | precision | recall | "
              "mean ADD of TPs (mm) | s / frame |\n|---|---|---|---|---|---|\n";
  for (const Point& p : stages) {
    char row[256];
    std::snprintf(row, sizeof row, "| %s | %.3f | %.3f | %.3f | %.1f | %.2f |\n", p.label.c_str(), p.mean_f1, p.precision,
                  p.recall, p.mean_tp_error_mm, p.median_frame_s);
    markdown << row;
    csv << "final_stage," << p.label << ',' << p.mean_f1 << ",,," << p.median_frame_s << '\n';
  }
  std::printf("written to %s in %.0f s\n", out.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return 0;
}
