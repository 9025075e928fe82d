// Drives the real window's detector side on a generated dataset: trains a forest through the
// window (in the background), detects, steps the iteration slider and compares the views'
// pixels with the trace the core returned, selects a hypothesis, cancels a training run,
// presents and exports a video. Prints the timings the issue asks for.
#include <gtest/gtest.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <opencv2/videoio.hpp>

#include "background_task.h"
#include "detector_form.h"
#include "hypothesis_table.h"
#include "image_view.h"
#include "inspector_view.h"
#include "main_window.h"
#include "presentation_window.h"
#include "render/heat_map.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::widgets {
namespace {

// BGR cv::Mat of a view's QImage.
cv::Mat toMat(const QImage& image) {
  const QImage rgb = image.convertToFormat(QImage::Format_BGR888);
  cv::Mat m(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.constBits()), static_cast<size_t>(rgb.bytesPerLine()));
  return m.clone();
}

// Pixels where a and b differ, ignoring those within `radius` of the `skip` points.
long differing(const cv::Mat& a, const cv::Mat& b, const std::vector<cv::Point2d>& skip = {}, double radius = 0) {
  long n = 0;
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      if (a.at<cv::Vec3b>(y, x) == b.at<cv::Vec3b>(y, x)) continue;
      const bool near = std::any_of(skip.begin(), skip.end(), [&](const cv::Point2d& p) { return std::hypot(p.x - x, p.y - y) <= radius; });
      n += !near;
    }
  }
  return n;
}

struct Generated {
  test::TempDir dir;
  Generated() {
    synth::SceneGeneratorOptions scene;  // as the detector's end-to-end test: 3 joysticks
    scene.object_ids = {4};
    scene.instances_per_object = 3;
    scene.distractors = 4;
    scene.frames_per_scene = 3;
    scene.seed = 8;
    synth::generateDataset(dir.path(), scene);
  }
};

detector::TrainRequest joystickRequest(int trees) {
  detector::TrainRequest r;
  r.obj_id = 4;
  r.forest.trees = trees;
  r.training.patch_stride_px = 10;
  return r;
}

bool waitForTask(MainWindow& window, int timeout_ms) {
  if (!window.task()->isRunning()) return true;
  QSignalSpy spy(&window, &MainWindow::taskFinished);
  return spy.wait(timeout_ms);
}

TEST(Inspector, TrainDetectAndStepThroughTheIterations) {
  Generated data;
  MainWindow window;
  window.resize(1500, 950);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openDataset(QString::fromStdString(data.dir.path().string())));

  // Train through the window: in the background, then the forest is in use.
  const QString forest_path = QString::fromStdString((data.dir / "obj_000004.lchf").string());
  ASSERT_TRUE(window.startTraining(joystickRequest(3), forest_path));
  ASSERT_TRUE(waitForTask(window, 300000));
  ASSERT_EQ(window.forestCount(), 1) << window.lastError().toStdString();
  EXPECT_TRUE(std::filesystem::exists(forest_path.toStdString()));

  detector::DetectorOptions options = window.detectorForm()->options();
  options.latent.iterations = 6;
  options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
  options.localisation.max_hypotheses = 10;
  window.detectorForm()->setOptions(options);
  window.tabs()->setCurrentWidget(window.inspector());

  // Press Detect as a user would and time until the views are drawn.
  QPushButton* detect = nullptr;
  for (QPushButton* b : window.findChildren<QPushButton*>()) {
    if (b->text() == "Detect Frame") detect = b;
  }
  ASSERT_NE(detect, nullptr);
  QSignalSpy shown(&window, &MainWindow::detectionShown);
  QElapsedTimer clock;
  clock.start();
  QTest::mouseClick(detect, Qt::LeftButton);
  ASSERT_TRUE(shown.wait(120000)) << window.lastError().toStdString();
  QApplication::processEvents();  // the views paint
  const double detect_to_draw_ms = clock.nsecsElapsed() / 1e6;
  ASSERT_TRUE(waitForTask(window, 10000));

  InspectorView* inspector = window.inspector();
  const auto detection = window.cachedDetection(window.currentFrame()->im_id);
  ASSERT_NE(detection, nullptr);
  ASSERT_EQ(detection->objects.size(), 1u);
  const auto& trace = detection->objects[0].result.trace;
  ASSERT_EQ(static_cast<int>(trace.size()), options.latent.iterations + 1);
  EXPECT_EQ(inspector->iterationCount(), options.latent.iterations + 1);
  EXPECT_EQ(inspector->iterationSlider()->maximum(), options.latent.iterations);
  // The timing line says where the detection's time went, in whole milliseconds.
  const auto& result = detection->objects[0].result;
  EXPECT_TRUE(inspector->timingText().startsWith(QString("%1 ms: descent %2,").arg(result.seconds * 1e3, 0, 'f', 0)
                                                     .arg(result.stages.descent * 1e3, 0, 'f', 0)))
      << inspector->timingText().toStdString();
  const cv::Mat colour = window.currentFrame()->colour;

  // Every iteration: the views show exactly this iteration's maps of the trace.
  std::vector<double> switch_ms;
  std::vector<cv::Mat> votes_shown, foreground_shown;
  for (int k = 0; k <= options.latent.iterations; ++k) {
    QElapsedTimer t;
    t.start();
    inspector->iterationSlider()->setValue(k);
    QApplication::processEvents();
    switch_ms.push_back(t.nsecsElapsed() / 1e6);
    ASSERT_EQ(inspector->iteration(), k);
    const cv::Mat votes = toMat(inspector->votesView()->image());
    const cv::Mat foreground = toMat(inspector->foregroundView()->image());
    const cv::Mat expected_votes = blendOver(colour, colouriseHeat(trace[k].vote_map, mapMaximum(trace[k].vote_map)), inspector->votesOpacity());
    const cv::Mat expected_foreground = blendOver(colour, colouriseHeat(trace[k].foreground_probability, 1.0), inspector->foregroundOpacity());
    std::vector<cv::Point2d> peaks;
    for (const auto& h : trace[k].hypotheses) peaks.push_back(InspectorView::peakOf(h, window.currentFrame()->camera.intrinsics));
    EXPECT_EQ(differing(votes, expected_votes, peaks, 12.0), 0) << "iteration " << k;
    EXPECT_GT(differing(votes, expected_votes), 0) << "the peaks are marked at iteration " << k;
    EXPECT_EQ(differing(foreground, expected_foreground), 0) << "iteration " << k;
    EXPECT_EQ(inspector->table()->rowCount(), static_cast<int>(trace[k].hypotheses.size()));
    votes_shown.push_back(votes);
    foreground_shown.push_back(foreground);
  }
  // The maps change with the iterations: other trees vote, and p_fg is updated (Eq. 9).
  EXPECT_GT(differing(votes_shown[0], votes_shown[1]), 1000);
  EXPECT_GT(differing(foreground_shown[0], foreground_shown.back()), 1000);

  // Zoom one view: the others follow.
  ImageView* hyp_view = inspector->hypothesesView();
  QWheelEvent wheel(QPointF(100, 100), hyp_view->mapToGlobal(QPointF(100, 100)), QPoint(), QPoint(0, 240), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(hyp_view, &wheel);
  EXPECT_GT(hyp_view->viewScale(), 0.0);
  for (ImageView* v : {inspector->votesView(), inspector->foregroundView(), inspector->masksView()}) {
    EXPECT_DOUBLE_EQ(v->viewScale(), hyp_view->viewScale());
    EXPECT_EQ(v->viewOffset(), hyp_view->viewOffset());
  }

  // Click a hypothesis row: it is highlighted (white) in the colour and mask views.
  HypothesisTable* table = inspector->table();
  ASSERT_GT(table->rowCount(), 0);
  const cv::Mat before = toMat(inspector->hypothesesView()->image());
  cv::Mat white_before;
  cv::inRange(before, cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), white_before);
  const QRect cell = table->visualRect(table->model()->index(0, 1));
  QTest::mouseClick(table->viewport(), Qt::LeftButton, Qt::NoModifier, cell.center());
  EXPECT_EQ(inspector->selectedHypothesis(), 0);
  cv::Mat white_after;
  cv::inRange(toMat(inspector->hypothesesView()->image()), cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), white_after);
  EXPECT_GT(cv::countNonZero(white_after), cv::countNonZero(white_before) + 100);

  // Hovering reports depth, foreground probability and votes.
  const QString info = inspector->describePixel(QPoint(320, 240));
  EXPECT_TRUE(info.contains("depth") && info.contains("p_fg") && info.contains("votes")) << info.toStdString();

  // Going back to the frame is instant: the result is cached.
  window.showFrameIndex(1);
  EXPECT_FALSE(inspector->hasDetection());
  window.showFrameIndex(0);
  EXPECT_TRUE(inspector->hasDetection());

  std::sort(switch_ms.begin(), switch_ms.end());
  std::printf("[ timing ] detect pressed -> first drawn result: %.0f ms (640x480, 3 trees, %d iterations)\n",
              detect_to_draw_ms, options.latent.iterations);
  std::printf("[ timing ] iteration switch (slider -> views redrawn): median %.1f ms, max %.1f ms over %zu switches\n",
              switch_ms[switch_ms.size() / 2], switch_ms.back(), switch_ms.size());

  // Presentation: full-screen playback of the scene, keyboard control.
  ASSERT_TRUE(window.startPresentation());
  ASSERT_TRUE(waitForTask(window, 300000));
  PresentationWindow* present = window.presentation();
  ASSERT_NE(present, nullptr);
  EXPECT_EQ(present->frameCount(), 3);
  EXPECT_TRUE(present->isPlaying());
  QTest::keyClick(present, Qt::Key_Space);
  EXPECT_FALSE(present->isPlaying());
  present->showIndex(0);
  const QImage first = present->shownImage();
  QTest::keyClick(present, Qt::Key_Right);
  EXPECT_EQ(present->index(), 1);
  QTest::keyClick(present, Qt::Key_L);  // next layout: detections | foreground, twice as wide
  EXPECT_EQ(present->shownImage().width(), 2 * first.width());
  QTest::keyClick(present, Qt::Key_Escape);

  // Export of the playback as a video: every frame, readable back.
  const std::string video = (data.dir / "demo.avi").string();
  ASSERT_TRUE(window.exportPresentation(QString::fromStdString(video)));
  ASSERT_TRUE(waitForTask(window, 300000));
  cv::VideoCapture capture(video);
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  for (cv::Mat f; capture.read(f);) ++frames;
  EXPECT_EQ(frames, 3);
}

TEST(Inspector, CancelledTrainingLeavesNoFileAndTheWindowResponsive) {
  Generated data;
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  ASSERT_TRUE(window.openDataset(QString::fromStdString(data.dir.path().string())));
  const std::string out = (data.dir / "cancelled.lchf").string();
  QSignalSpy progress(window.task(), &BackgroundTask::progress);
  ASSERT_TRUE(window.startTraining(joystickRequest(10), QString::fromStdString(out)));
  ASSERT_TRUE(progress.wait(60000));
  // The event loop keeps running while the worker trains: a queued call gets through at once.
  // Median of 15 samples, as the machine is shared (one stall is noise, a frozen loop is not).
  std::vector<double> latency_ms;
  for (int i = 0; i < 15; ++i) {
    QElapsedTimer clock;
    clock.start();
    bool ran = false;
    QTimer::singleShot(0, &window, [&] { ran = true; });
    while (!ran && clock.elapsed() < 5000) QApplication::processEvents(QEventLoop::AllEvents, 5);
    latency_ms.push_back(clock.nsecsElapsed() / 1e6);
    QTest::qWait(30);
  }
  std::sort(latency_ms.begin(), latency_ms.end());
  EXPECT_LT(latency_ms[latency_ms.size() / 2], 50.0) << "the window is not responsive while training";
  std::printf("[ timing ] event-loop latency while training: median %.1f ms, max %.1f ms\n", latency_ms[latency_ms.size() / 2],
              latency_ms.back());
  EXPECT_TRUE(window.task()->isRunning());
  QSignalSpy finished(&window, &MainWindow::taskFinished);
  QTest::keyClick(&window, Qt::Key_Escape);  // Detect > Cancel
  ASSERT_TRUE(finished.wait(60000));
  EXPECT_EQ(finished.first().at(1).toBool(), true) << "finished as cancelled";
  EXPECT_EQ(window.forestCount(), 0);
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(data.dir.path())) {
    EXPECT_EQ(e.path().string().find("cancelled"), std::string::npos) << "left behind: " << e.path();
  }
}

TEST(Inspector, BadForestAndMissingForestAreErrorsInTheWindow) {
  Generated data;
  MainWindow window;
  ASSERT_TRUE(window.openDataset(QString::fromStdString(data.dir.path().string())));
  EXPECT_FALSE(window.detectCurrentFrame());
  EXPECT_TRUE(window.lastError().contains("No forest")) << window.lastError().toStdString();
  test::writeText(data.dir / "broken.lchf", "LCHFFRST but not really");
  EXPECT_FALSE(window.loadForest(QString::fromStdString((data.dir / "broken.lchf").string())));
  EXPECT_TRUE(window.lastError().contains("broken.lchf")) << window.lastError().toStdString();
  EXPECT_FALSE(window.exportTrace(QString::fromStdString(data.dir.path().string())));
}

}  // namespace
}  // namespace lchf::widgets
