// Issue 19 in the real window: a recording (paired colour/depth folders with an OpenCV
// calibration file, from a generated handheld sequence whose truth is known) imported through
// File > Import Recording..., opened in the Annotate tab, and every camera registered by one
// click on Track Cameras, no keypoint clicked; the cameras checked against the truth. Then the
// whole annotation of the 5-instance sequence with the detector's proposals (import, track,
// load forests, Propose Instances, Accept All, ICP, export), every user action counted, the
// exported scene checked against the truth.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QMenuBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <chrono>
#include <cstdio>
#include <set>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "annotation_panel.h"
#include "annotation_session.h"
#include "background_task.h"
#include "dataset/bop_json.h"
#include "dataset/dataset.h"
#include "eval/pose_error.h"
#include "lchf/forest_io.h"
#include "lchf/train_object.h"
#include "image_view.h"
#include "import_recording_dialog.h"
#include "main_window.h"
#include "synth/scene_generator.h"
#include "recording_writer.h"
#include "render/rasterizer.h"
#include "test_support.h"

namespace lchf::widgets {
namespace {
namespace fs = std::filesystem;

QAction* menuAction(QMainWindow* window, const QString& text) {
  for (QAction* a : window->menuBar()->findChildren<QAction*>()) {
    if (a->text() == text) return a;
  }
  return nullptr;
}

QPushButton* button(QWidget* parent, const QString& text) {
  for (QPushButton* b : parent->findChildren<QPushButton*>()) {
    if (b->text() == text) return b;
  }
  return nullptr;
}

// File > Import Recording..., the three fields typed, Import: 5 actions. Returns them once the
// import has finished and the scene is open in the Annotate tab.
int importThroughTheMenu(MainWindow* window, const test::WrittenRecording& recording, const fs::path& dataset) {
  QAction* import = menuAction(window, "&Import Recording...");
  EXPECT_NE(import, nullptr);
  if (import == nullptr) return 0;
  bool filled = false;
  QTimer::singleShot(0, [&] {
    auto* dialog = qobject_cast<ImportRecordingDialog*>(QApplication::activeModalWidget());
    if (dialog == nullptr) return;
    QTest::keyClicks(dialog->sourceEdit(), QString::fromStdString(recording.dir.string()));
    QTest::keyClicks(dialog->datasetEdit(), QString::fromStdString(dataset.string()));
    QTest::keyClicks(dialog->calibrationEdit(), QString::fromStdString(recording.calibration.string()));
    filled = true;
    QTest::mouseClick(button(dialog, "Import"), Qt::LeftButton);
  });
  QSignalSpy imported(window, &MainWindow::taskFinished);
  import->trigger();
  EXPECT_TRUE(filled) << "the dialog did not open";
  EXPECT_TRUE(imported.count() > 0 || imported.wait(120000));
  EXPECT_TRUE(imported.count() > 0 && imported.first().at(0).toBool()) << window->lastError().toStdString();
  QTest::qWait(50);
  EXPECT_EQ(window->tabs()->currentWidget(), window->annotation());
  return 1 + 3 + 1;
}

// Clicks `b` and waits for the panel's background task it starts; false when it failed.
bool clickAndWait(AnnotationPanel* panel, QPushButton* b, int timeout_ms) {
  if (b == nullptr) return false;
  QSignalSpy finished(panel, &AnnotationPanel::taskFinished);
  QTest::mouseClick(b, Qt::LeftButton);
  if (!finished.wait(timeout_ms)) return false;
  QTest::qWait(50);
  return finished.first().at(0).toBool();
}

TEST(ImportAndTrackInTheStudio, ARecordingImportedFromTheMenuAndTrackedWithOneClick) {
  test::TempDir dir;
  synth::SceneGeneratorOptions scene;
  scene.object_ids = {1, 2, 3, 4, 5};
  scene.instances_per_object = 1;
  scene.frames_per_scene = 12;
  scene.seed = 11;
  synth::generateDataset(dir / "truth", scene);
  const auto truth = Dataset::open(dir / "truth");
  const test::WrittenRecording recording = test::writePairedRecording(*truth, 0, dir / "recording");
  const std::vector<Rigid3d>& true_cam_from_world = recording.true_cam_from_world;

  MainWindow window;
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  int actions = importThroughTheMenu(&window, recording, dir / "annotated");
  AnnotationPanel* panel = window.annotation();
  ASSERT_EQ(panel->frameTable()->rowCount(), 12);

  // Track Cameras.
  ASSERT_TRUE(clickAndWait(panel, button(panel, "Track Cameras"), 180000)) << panel->lastError().toStdString();
  ++actions;
  for (int row = 0; row < panel->frameTable()->rowCount(); ++row) {
    const QTableWidgetItem* item = panel->frameTable()->item(row, 6);
    ASSERT_NE(item, nullptr) << "row " << row;
    EXPECT_FALSE(item->text().startsWith("failed")) << item->text().toStdString();
  }
  const annotation::AnnotationProject& project = panel->session()->project();
  ASSERT_EQ(project.cameras.size(), 12u);
  const int ref = project.reference_im_id;
  double worst_mm = 0.0, worst_deg = 0.0;
  for (const auto& [im_id, camera] : project.cameras) {
    const Rigid3d diff = (true_cam_from_world[ref] * true_cam_from_world[im_id].inverse()).inverse() * camera.world_from_cam;
    worst_mm = std::max(worst_mm, diff.translation.norm());
    worst_deg = std::max(worst_deg, Eigen::AngleAxisd(diff.rotation).angle() * 180.0 / M_PI);
  }
  std::printf("[ studio ] imported and tracked 12 frames in %d user actions; worst camera %.2f mm / %.3f deg\n", actions,
              worst_mm, worst_deg);
  EXPECT_LT(worst_mm, 2.0);
  EXPECT_LT(worst_deg, 0.3);
  // One undoable edit.
  panel->session()->undoStack()->undo();
  EXPECT_LE(panel->session()->project().cameras.size(), 1u);
}

// The first row of `table` whose column 0 holds `id` (Qt::UserRole), clicked.
void clickRow(QTableWidget* table, int id) {
  for (int row = 0; row < table->rowCount(); ++row) {
    if (table->item(row, 0)->data(Qt::UserRole).toInt() != id) continue;
    const QRect rect = table->visualItemRect(table->item(row, 1));
    QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, rect.center());
    return;
  }
  ADD_FAILURE() << "no row for " << id;
}

TEST(ProposeInstancesInTheStudio, TheFiveInstanceSequenceAnnotatedWithProposalsInFewActionsMatchesTheTruth) {
  test::TempDir dir;
  synth::SceneGeneratorOptions scene;
  scene.object_ids = {1, 2, 3, 4, 5};
  scene.instances_per_object = 1;
  scene.frames_per_scene = 20;
  scene.seed = 7;
  synth::generateDataset(dir / "truth", scene);
  const auto truth = Dataset::open(dir / "truth");
  const test::WrittenRecording recording = test::writePairedRecording(*truth, 0, dir / "recording");
  // The user's dataset holds the objects' models; the forests were trained from them before
  // (as tests/core/proposals/proposal_e2e_test.cpp trains them; not part of the annotation).
  fs::create_directories(dir / "mine");
  fs::copy(dir / "truth" / "models", dir / "mine" / "models");
  std::vector<QString> forest_files;
  for (int obj_id : scene.object_ids) {
    const fs::path file = dir / ("obj" + std::to_string(obj_id) + ".lchf");
    detector::saveForest(file, test::annotationForest(*truth->model(obj_id), obj_id, recording.intrinsics));
    forest_files.push_back(QString::fromStdString(file.string()));
  }

  MainWindow window;
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  const auto started = std::chrono::steady_clock::now();
  int actions = importThroughTheMenu(&window, recording, dir / "mine");
  AnnotationPanel* panel = window.annotation();
  ASSERT_EQ(panel->frameTable()->rowCount(), 20);
  ASSERT_TRUE(clickAndWait(panel, button(panel, "Track Cameras"), 180000)) << panel->lastError().toStdString();
  ++actions;
  // Detector dock, Load...: one file dialog with the five files.
  for (const QString& f : forest_files) ASSERT_TRUE(window.loadForest(f)) << window.lastError().toStdString();
  actions += 2;
  ASSERT_EQ(window.forestCount(), 5);

  // The Proposals tab, Propose Instances.
  panel->toolTabs()->setCurrentIndex(2);
  ++actions;
  ASSERT_TRUE(clickAndWait(panel, button(panel, "Propose Instances"), 600000)) << panel->lastError().toStdString();
  ++actions;
  const annotation::AnnotationProject& project = panel->session()->project();
  std::multiset<int> proposed;
  for (const auto& [id, p] : project.proposals) proposed.insert(p.obj_id);
  EXPECT_EQ(proposed, std::multiset<int>({1, 2, 3, 4, 5})) << "one proposal per instance, none false";
  EXPECT_EQ(panel->proposalTable()->rowCount(), static_cast<int>(project.proposals.size()));
  EXPECT_TRUE(project.instances.empty());
  // Drawn apart from instances: in the colour image a proposal is an outline, its inside shows
  // the frame as it is (an instance there would be filled).
  {
    const annotation::InstanceProposal& p = project.proposals.begin()->second;
    const int im_id = panel->currentImId();
    const Frame f = Dataset::open(dir / "mine")->loadFrame(0, im_id);
    const Rigid3d cam_from_model = project.cameras.at(im_id).world_from_cam.inverse() * p.world_from_model;
    cv::Mat inside = renderMask(f.camera.intrinsics, {truth->model(p.obj_id).get(), cam_from_model});
    cv::Mat outline;
    cv::dilate(inside, outline, cv::Mat(), {-1, -1}, 2);
    cv::erode(inside, inside, cv::Mat(), {-1, -1}, 6);
    const QImage shown = panel->imageView()->image().convertToFormat(QImage::Format_RGB888);
    ASSERT_EQ(shown.width(), f.colour.cols);
    int same = 0, pixels = 0, outline_changed = 0, outline_pixels = 0;
    for (int v = 0; v < inside.rows; ++v) {
      for (int u = 0; u < inside.cols; ++u) {
        const QColor c = shown.pixelColor(u, v);
        const cv::Vec3b raw = f.colour.at<cv::Vec3b>(v, u);
        const bool unchanged = c.red() == raw[2] && c.green() == raw[1] && c.blue() == raw[0];
        if (inside.at<uint8_t>(v, u) != 0) {
          ++pixels;
          same += unchanged;
        } else if (outline.at<uint8_t>(v, u) != 0) {
          ++outline_pixels;
          outline_changed += !unchanged;
        }
      }
    }
    ASSERT_GT(pixels, 100);
    EXPECT_GT(same, 0.8 * pixels) << "the inside of a proposal is left as it is (the label aside)";
    EXPECT_GT(outline_changed, 0.15 * outline_pixels) << "its outline is drawn";
  }
  // Selecting one, then Accept All.
  clickRow(panel->proposalTable(), project.proposals.begin()->first);
  EXPECT_EQ(panel->selectedProposal(), project.proposals.begin()->first);
  QTest::mouseClick(button(panel, "Accept All"), Qt::LeftButton);
  ++actions;
  ASSERT_EQ(project.instances.size(), 5u);
  EXPECT_TRUE(project.proposals.empty());
  for (const auto& [id, instance] : project.instances) EXPECT_EQ(instance.provenance, annotation::Provenance::kProposed);

  // The Instances tab; each instance selected and refined on the fused cloud.
  panel->toolTabs()->setCurrentIndex(1);
  ++actions;
  std::vector<int> ids;
  for (const auto& [id, instance] : project.instances) ids.push_back(id);
  for (int id : ids) {
    clickRow(panel->instanceTable(), id);
    ASSERT_EQ(panel->selectedInstance(), id);
    ASSERT_TRUE(clickAndWait(panel, button(panel, "ICP: All Frames"), 120000)) << panel->lastError().toStdString();
    actions += 2;
    EXPECT_EQ(project.instances.at(id).provenance, annotation::Provenance::kIcp);
  }
  // Export BOP Scene... (the button, the folder chosen).
  const fs::path out = dir / "export" / "000000";
  {
    QSignalSpy exported(panel, &AnnotationPanel::taskFinished);
    ASSERT_TRUE(panel->exportScene(QString::fromStdString(out.string())));
    ASSERT_TRUE(exported.wait(120000));
    ASSERT_TRUE(exported.first().at(0).toBool()) << panel->lastError().toStdString();
  }
  actions += 2;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const SceneGt exported = bop::readSceneGt(out / "scene_gt.json");
  double worst_pct = 0.0;
  for (int im_id : truth->scene(0)->imageIds()) {
    const Frame f = truth->loadFrame(0, im_id);
    ASSERT_EQ(exported.at(im_id).size(), f.gt.size());
    for (const GtInstance& g : f.gt) {
      double best = 1e9;
      for (const GtInstance& e : exported.at(im_id)) {
        if (e.obj_id != g.obj_id) continue;
        const ModelInfo& info = truth->modelsInfo().at(g.obj_id);
        best = std::min(best, 100.0 * eval::poseError(eval::evaluationPoints(*truth->model(g.obj_id), 500), info.isSymmetric(),
                                                      e.cam_from_model, g.cam_from_model) / info.diameter);
      }
      worst_pct = std::max(worst_pct, best);
    }
  }
  std::printf("[ studio ] 5-instance sequence annotated with proposals in %d user actions (%.0f s); exported scene: "
              "worst ADD %.2f%% of the diameter over 20 frames\n", actions, seconds, worst_pct);
  EXPECT_LT(worst_pct, 2.0);
  EXPECT_LE(actions, 30);
}

}  // namespace
}  // namespace lchf::widgets
