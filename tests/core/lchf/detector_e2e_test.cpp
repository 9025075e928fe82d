// End to end: a small forest trained on a bundled object, run on a generated cluttered scene.
#include <gtest/gtest.h>

#include "dataset/dataset.h"
#include "eval/pose_error.h"
#include "lchf/detector.h"
#include "lchf/forest.h"
#include "lchf/train_object.h"
#include "synth/bundled_objects.h"
#include "synth/scene_generator.h"
#include "test_support.h"

#include <opencv2/imgcodecs.hpp>
#include <tuple>

namespace lchf::detector {
namespace {

struct Fixture {
  test::TempDir dir;
  std::shared_ptr<Dataset> dataset;
  Forest forest;
  ObjectModel model;
};

// The joystick (4): three instances with clutter; a 3-tree forest from level-2 views.
Fixture& fixture() {
  static Fixture f = [] {
    Fixture fx;
    synth::SceneGeneratorOptions scene;
    scene.object_ids = {4};
    scene.instances_per_object = 3;
    scene.distractors = 4;
    scene.frames_per_scene = 3;
    scene.seed = 8;
    synth::generateDataset(fx.dir.path(), scene);
    fx.dataset = Dataset::open(fx.dir.path());
    fx.model = *fx.dataset->model(4);
    TrainRequest request;  // as lchf train does it
    request.obj_id = 4;
    request.training.camera = scene.intrinsics;
    request.training.patch_stride_px = 10;
    request.forest.trees = 3;
    fx.forest = trainObjectForest(fx.model, request);
    return fx;
  }();
  return f;
}

// One detection on frame `im_id` of the fixture's scene, with the mesh (verification on).
DetectionResult detectOnFrame(int im_id, const DetectorOptions& options) {
  Fixture& fx = fixture();
  const Frame frame = fx.dataset->loadFrame(0, im_id);
  const Modalities m = computeModalities(frame.colour, frame.depth_mm, frame.camera.intrinsics, fx.forest.modalities);
  return detect(fx.forest, m, frame.camera.intrinsics, options, &fx.model);
}

// The mean of a foreground map on the instances' visible pixels and off them (measured pixels).
std::pair<double, double> foregroundOnAndOff(const cv::Mat& fg, const Frame& frame, int im_id) {
  cv::Mat on = cv::Mat::zeros(fg.size(), CV_8U);
  const auto scene = fixture().dataset->scene(0);
  for (size_t g = 0; g < frame.gt.size(); ++g) on |= cv::imread(scene->layout.maskVisib(im_id, static_cast<int>(g)).string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat measured = frame.depth_mm > 0;
  return {cv::mean(fg, on & measured)[0], cv::mean(fg, ~on & measured)[0]};
}

struct FrameOutcome {
  int found = 0;       // ground-truth instances matched by a valid hypothesis within 0.15 d
  int valid = 0;       // valid hypotheses
  int correct = 0;     // valid hypotheses that match an instance
  double fg_inside = 0, fg_outside = 0;  // mean foreground probability on / off the instances
};

FrameOutcome runFrame(int im_id, int iterations, int in_plane_search = 1) {
  Fixture& fx = fixture();
  const Frame frame = fx.dataset->loadFrame(0, im_id);
  const Modalities m = computeModalities(frame.colour, frame.depth_mm, frame.camera.intrinsics, fx.forest.modalities);
  DetectorOptions options;
  options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
  options.localisation.max_hypotheses = 10;
  options.latent.iterations = iterations;
  options.descent.in_plane_search = in_plane_search;
  options.icp_refine = true;
  const DetectionResult result = detect(fx.forest, m, frame.camera.intrinsics, options, &fx.model);
  const auto points = eval::evaluationPoints(fx.model);
  const double limit = 0.15 * fx.model.diameter();
  FrameOutcome out;
  std::vector<bool> used(frame.gt.size(), false);
  for (const Hypothesis& h : result.hypotheses) {
    if (!h.valid) continue;
    ++out.valid;
    for (size_t g = 0; g < frame.gt.size(); ++g) {
      if (!used[g] && eval::addError(points, h.cam_from_model, frame.gt[g].cam_from_model) <= limit) {
        used[g] = true;
        ++out.correct;
        break;
      }
    }
  }
  for (bool u : used) out.found += u;
  // Foreground map of the last iteration against the instances' visible masks.
  std::tie(out.fg_inside, out.fg_outside) = foregroundOnAndOff(result.trace.back().foreground_probability, frame, im_id);
  return out;
}

}  // namespace

// The target: at least 2 of the 3 instances per frame within ADD 0.15 x diameter. Two of
// the joysticks lie on their sides at yaws that turn them about the viewing ray, which the
// single-roll training views do not show: the paper's detector finds the standing one only
// (1 of 3 per frame, kept as a regression bound); the in-plane search (8 turns of 45 degrees,
// beyond the paper) reaches the target in every frame.
TEST(DetectorEndToEnd, FindsInstancesInAClutteredScene) {
  int found_paper = 0;
  for (int im_id = 0; im_id < 3; ++im_id) {
    const FrameOutcome paper = runFrame(im_id, 0);
    const FrameOutcome searched = runFrame(im_id, 0, 8);
    found_paper += paper.found;
    std::printf("frame %d: paper's detector %d of 3 found (%d of %d valid correct); in-plane search %d of 3 (%d of %d)\n", im_id,
                paper.found, paper.correct, paper.valid, searched.found, searched.correct, searched.valid);
    EXPECT_GE(searched.found, 2) << "frame " << im_id;
  }
  EXPECT_GE(found_paper, 3);
}

// Beyond the paper: the leaves' background priors, learnt at training from generic background
// frames (never this scene), already tell the joysticks from the table and its clutter before
// any iteration; the paper's iteration 0 has p_fg = 1 everywhere.
TEST(DetectorEndToEnd, BackgroundPriorsStartTheObjectAboveItsClutter) {
  Fixture& fx = fixture();
  EXPECT_EQ(fx.forest.background_frames, TrainRequest().background_frames);
  for (int im_id = 0; im_id < 3; ++im_id) {
    DetectorOptions options;
    options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
    options.localisation.max_hypotheses = 10;
    options.latent.iterations = 0;
    options.verification.verify_rotations = 0;
    const Frame frame = fx.dataset->loadFrame(0, im_id);
    const auto [on, off] = foregroundOnAndOff(detectOnFrame(im_id, options).trace.front().foreground_probability, frame, im_id);
    options.latent.background_prior = false;
    const cv::Mat paper = detectOnFrame(im_id, options).trace.front().foreground_probability;
    const auto [on_paper, off_paper] = foregroundOnAndOff(paper, frame, im_id);
    std::printf("frame %d: iteration 0 mean p_fg on the joysticks %.3f, off them %.3f (the paper's: %.3f, %.3f)\n", im_id, on,
                off, on_paper, off_paper);
    EXPECT_GT(on, off + 0.1) << "frame " << im_id;
    double lo, hi;  // the paper's: 1 in every cell with a patch
    cv::minMaxLoc(paper, &lo, &hi, nullptr, nullptr, paper > 0);
    EXPECT_EQ(lo, 1.0);
    EXPECT_EQ(hi, 1.0);
  }
}

TEST(DetectorEndToEnd, TraceHasEveryIterationAndForegroundMapsAreProbabilities) {
  Fixture& fx = fixture();
  const Frame frame = fx.dataset->loadFrame(0, 0);
  const Modalities m = computeModalities(frame.colour, frame.depth_mm, frame.camera.intrinsics, fx.forest.modalities);
  DetectorOptions options;
  options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
  options.localisation.max_hypotheses = 10;
  options.latent.iterations = 4;
  const DetectionResult result = detect(fx.forest, m, frame.camera.intrinsics, options, &fx.model);
  ASSERT_EQ(result.trace.size(), 5u);  // iterations 0..4 (4 is the final vote)
  for (size_t i = 0; i < result.trace.size(); ++i) {
    const IterationTrace& t = result.trace[i];
    EXPECT_EQ(t.iteration, static_cast<int>(i));
    EXPECT_EQ(t.vote_map.size(), frame.colour.size());
    double lo, hi;
    cv::minMaxLoc(t.foreground_probability, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    // Co-training: the halves alternate; the final vote uses every tree.
    if (i + 1 < result.trace.size()) {
      EXPECT_EQ(t.trees.size(), i % 2 == 0 ? 2u : 1u);
    }
  }
  EXPECT_EQ(result.trace.back().trees.size(), 3u);
  // The paper's iteration 0 votes with p_fg = 1 everywhere (the forest's background priors
  // off; with them, see BackgroundPriorsStartTheObjectAboveItsClutter).
  DetectorOptions paper = options;
  paper.latent.background_prior = false;
  paper.verification.verify_rotations = 0;
  const DetectionResult plain = detect(fx.forest, m, frame.camera.intrinsics, paper, &fx.model);
  const cv::Mat& fg0 = plain.trace.front().foreground_probability;
  double lo0, hi0;
  cv::minMaxLoc(fg0, &lo0, &hi0, nullptr, nullptr, fg0 > 0);  // the cells of sampled patches
  EXPECT_EQ(lo0, 1.0);
  EXPECT_EQ(hi0, 1.0);
  EXPECT_GT(cv::countNonZero(fg0), frame.colour.total() / 4);
  // The stage times account for the detection: each stage ran, and together they are the
  // whole time but for bookkeeping between them.
  const StageSeconds& st = result.stages;
  EXPECT_GT(st.descent, 0.0);
  EXPECT_GT(st.voting, 0.0);
  EXPECT_GT(st.localisation, 0.0);
  EXPECT_GT(st.verification, 0.0);  // the mesh was given: the final round verified
  EXPECT_GT(st.labelling, 0.0);
  const double sum = st.descent + st.voting + st.localisation + st.verification + st.labelling + st.refinement;
  EXPECT_LE(sum, result.seconds + 1e-6);
  EXPECT_GE(sum, 0.8 * result.seconds);
}

TEST(DetectorEndToEnd, IterationsDoNotLowerPrecisionOnTheOccludedScene) {
  // The scene has an occluder and clutter; precision of the valid hypotheses over its frames,
  // without iterations and with the default 10.
  int valid0 = 0, correct0 = 0, valid10 = 0, correct10 = 0;
  for (int im_id = 0; im_id < 3; ++im_id) {
    const FrameOutcome a = runFrame(im_id, 0), b = runFrame(im_id, 10);
    valid0 += a.valid, correct0 += a.correct, valid10 += b.valid, correct10 += b.correct;
  }
  std::printf("precision without iterations %d/%d, with 10: %d/%d\n", correct0, valid0, correct10, valid10);
  ASSERT_GT(valid0, 0);
  ASSERT_GT(valid10, 0);
  EXPECT_GE(static_cast<double>(correct10) / valid10, static_cast<double>(correct0) / valid0);
}

TEST(DetectorEndToEnd, IterationsMoveForegroundProbabilityOntoTheInstances) {
  const FrameOutcome o = runFrame(0, 4);
  std::printf("foreground probability: %.3f on the instances, %.3f elsewhere\n", o.fg_inside, o.fg_outside);
  EXPECT_GT(o.fg_inside, o.fg_outside);
}

}  // namespace lchf::detector

namespace lchf::detector {

// Detections reuse their thread's vote buffers (detector.cpp, Workspace): a detection after
// others with different settings and frames gives exactly what it gives on its own.
TEST(DetectorEndToEnd, ReusedBuffersGiveTheSameDetections) {
  auto run = [&](int im_id, int search) {
    DetectorOptions options;
    options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
    options.localisation.max_hypotheses = 10;
    options.latent.iterations = 2;
    options.descent.in_plane_search = search;
    return detectOnFrame(im_id, options);
  };
  const DetectionResult first = run(0, 1);
  run(1, 8);
  run(2, 2);
  const DetectionResult again = run(0, 1);
  ASSERT_EQ(first.hypotheses.size(), again.hypotheses.size());
  ASSERT_FALSE(first.hypotheses.empty());
  for (size_t i = 0; i < first.hypotheses.size(); ++i) {
    EXPECT_EQ(first.hypotheses[i].score, again.hypotheses[i].score);
    EXPECT_EQ((first.hypotheses[i].cam_from_model.matrix() - again.hypotheses[i].cam_from_model.matrix()).norm(), 0.0);
  }
  ASSERT_EQ(first.trace.size(), again.trace.size());
  for (size_t i = 0; i < first.trace.size(); ++i) EXPECT_EQ(cv::norm(first.trace[i].vote_map, again.trace[i].vote_map, cv::NORM_INF), 0.0);
  // The trace's maps are its own, not the buffers the next round overwrote.
  EXPECT_GT(cv::norm(first.trace.front().vote_map, first.trace.back().vote_map, cv::NORM_INF), 0.0);
}

}  // namespace lchf::detector

namespace lchf::detector {

// verify_iterations: every round's hypotheses are verified (their depth agreement is a
// verification score, and a valid one reached min_verification); without it only the final
// round's are (the others keep the paper's vote score alone, agreement 1).
TEST(DetectorEndToEnd, VerifiedIterationsJudgeEveryRoundByRendering) {
  DetectorOptions options;
  options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
  options.localisation.max_hypotheses = 10;
  options.latent.iterations = 2;
  for (bool every_round : {false, true}) {
    options.latent.verify_iterations = every_round;
    const DetectionResult result = detectOnFrame(0, options);
    ASSERT_EQ(result.trace.size(), 3u);
    for (const IterationTrace& t : result.trace) {
      const bool verified = every_round || t.iteration == options.latent.iterations;
      ASSERT_FALSE(t.hypotheses.empty());
      for (const Hypothesis& h : t.hypotheses) {
        if (verified) {
          EXPECT_LT(h.depth_agreement, 1.0) << "iteration " << t.iteration;
          if (h.valid) {
            EXPECT_GE(h.depth_agreement, options.verification.min_verification);
          }
        } else {
          EXPECT_EQ(h.depth_agreement, 1.0) << "iteration " << t.iteration;
        }
      }
    }
  }
}

}  // namespace lchf::detector
