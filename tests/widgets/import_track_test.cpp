// Issue 19 in the real window: a recording (paired colour/depth folders with an OpenCV
// calibration file, from a generated handheld sequence whose truth is known) imported through
// File > Import Recording..., opened in the Annotate tab, and every camera registered by one
// click on Track Cameras, no keypoint clicked; the cameras checked against the truth.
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
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "annotation_panel.h"
#include "annotation_session.h"
#include "background_task.h"
#include "dataset/dataset.h"
#include "import_recording_dialog.h"
#include "main_window.h"
#include "synth/scene_generator.h"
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

TEST(ImportAndTrackInTheStudio, ARecordingImportedFromTheMenuAndTrackedWithOneClick) {
  test::TempDir dir;
  synth::SceneGeneratorOptions scene;
  scene.object_ids = {1, 2, 3, 4, 5};
  scene.instances_per_object = 1;
  scene.frames_per_scene = 12;
  scene.seed = 11;
  synth::generateDataset(dir / "truth", scene);
  const auto truth = Dataset::open(dir / "truth");
  std::vector<Rigid3d> true_cam_from_world;
  const fs::path rec = dir / "recording";
  fs::create_directories(rec / "color");
  fs::create_directories(rec / "depth");
  Intrinsics k;
  for (int im_id : truth->scene(0)->imageIds()) {
    const Frame f = truth->loadFrame(0, im_id);
    true_cam_from_world.push_back(*f.camera.cam_from_world);
    k = f.camera.intrinsics;
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", im_id);
    cv::imwrite((rec / "color" / name).string(), f.colour);
    cv::Mat mm;
    f.depth_mm.convertTo(mm, CV_16U);  // a millimetre sensor
    cv::imwrite((rec / "depth" / name).string(), mm);
  }
  {
    cv::FileStorage fs((rec / "calibration.yml").string(), cv::FileStorage::WRITE);
    fs << "image_width" << k.width << "image_height" << k.height;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1));
  }

  MainWindow window;
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  int actions = 0;
  // File > Import Recording..., the three fields typed, Import.
  QAction* import = menuAction(&window, "&Import Recording...");
  ASSERT_NE(import, nullptr);
  bool filled = false;
  QTimer::singleShot(0, [&] {
    auto* dialog = qobject_cast<ImportRecordingDialog*>(QApplication::activeModalWidget());
    if (dialog == nullptr) return;
    QTest::keyClicks(dialog->sourceEdit(), QString::fromStdString(rec.string()));
    QTest::keyClicks(dialog->datasetEdit(), QString::fromStdString((dir / "annotated").string()));
    QTest::keyClicks(dialog->calibrationEdit(), QString::fromStdString((rec / "calibration.yml").string()));
    filled = true;
    QTest::mouseClick(button(dialog, "Import"), Qt::LeftButton);
  });
  QSignalSpy imported(&window, &MainWindow::taskFinished);
  import->trigger();
  actions += 1 + 3 + 1;
  ASSERT_TRUE(filled) << "the dialog did not open";
  ASSERT_TRUE(imported.count() > 0 || imported.wait(120000));
  ASSERT_TRUE(imported.first().at(0).toBool()) << window.lastError().toStdString();
  QTest::qWait(50);
  EXPECT_EQ(window.tabs()->currentWidget(), window.annotation());
  AnnotationPanel* panel = window.annotation();
  ASSERT_EQ(panel->frameTable()->rowCount(), 12);

  // Track Cameras.
  QPushButton* track = button(panel, "Track Cameras");
  ASSERT_NE(track, nullptr);
  QSignalSpy tracked(panel, &AnnotationPanel::taskFinished);
  QTest::mouseClick(track, Qt::LeftButton);
  ++actions;
  ASSERT_TRUE(tracked.wait(180000));
  ASSERT_TRUE(tracked.first().at(0).toBool()) << panel->lastError().toStdString();
  QTest::qWait(50);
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

}  // namespace
}  // namespace lchf::widgets
