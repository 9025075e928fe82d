// The studio's annotation tools driven through the real window with real mouse events on a
// generated handheld sequence whose truth is known: keypoints clicked in two frames fill the
// residual tables and register the frames; an instance is placed by point pairs (clicked on the
// mesh in the 3D view and in the image), by PnP, moved with nudges and by dragging the gizmo
// (the overlay follows), refined by ICP; every edit is undone and redone exactly; the scene is
// exported; a studio killed mid-session gives its work back on reopening.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QCoreApplication>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QThread>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "annotation/project.h"
#include "annotation_panel.h"
#include "annotation_session.h"
#include "background_task.h"
#include "dataset/bop_json.h"
#include "eval/pose_error.h"
#include "frame_view_3d.h"
#include "image_view.h"
#include "instance_gizmo.h"
#include "magnifier.h"
#include "main_window.h"
#include "render/rasterizer.h"
#include "synth/scene_generator.h"
#include "test_support.h"
#include "vtk_view.h"

namespace lchf::widgets {
namespace {

void generate(const std::filesystem::path& root) {
  synth::SceneGeneratorOptions scene;
  scene.object_ids = {1, 2};
  scene.instances_per_object = 1;
  scene.distractors = 2;
  scene.foreground_occluders = 0;
  scene.frames_per_scene = 3;
  scene.seed = 11;
  synth::generateDataset(root, scene);
}

QTableWidget* table(AnnotationPanel* p, bool frames) { return frames ? p->frameTable() : p->keypointTable(); }

QString cellText(QTableWidget* t, int row, int column) {
  const QTableWidgetItem* item = t->item(row, column);
  return item == nullptr ? QString() : item->text();
}

QPushButton* button(QWidget* parent, const QString& text) {
  for (QPushButton* b : parent->findChildren<QPushButton*>()) {
    if (b->text() == text) return b;
  }
  return nullptr;
}

// A real left click on the colour view at an image position (OpenCV convention).
void clickImage(AnnotationPanel* panel, const Eigen::Vector2d& pixel, Qt::KeyboardModifiers modifiers = {}) {
  ImageView* view = panel->imageView();
  const QPointF at = view->widgetPosOfPosition({pixel.x(), pixel.y()});
  QTest::mouseClick(view, Qt::LeftButton, modifiers, at.toPoint());
}

bool waitForPanelTask(AnnotationPanel* panel, int timeout_ms = 120000) {
  if (!panel->task()->isRunning()) return true;
  QSignalSpy spy(panel, &AnnotationPanel::taskFinished);
  return spy.wait(timeout_ms) && spy.first().at(0).toBool();
}

double rotationDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / M_PI;
}

// The README's annotation pictures come from these tests (scripts/take-screenshots.sh sets
// LCHF_SCREENSHOT_DIR); without it nothing is written.
void screenshot(QWidget* window, const char* name) {
  const char* dir = std::getenv("LCHF_SCREENSHOT_DIR");
  if (dir == nullptr) return;
  QTest::qWait(300);  // the 3D view renders
  EXPECT_TRUE(window->grab().save(QString("%1/%2.png").arg(dir, name)));
}

struct Truth {
  std::map<int, Rigid3d> cam_from_world;  // per image
  std::vector<GtInstance> gt0;            // frame 0's ground truth
};

Truth truthOf(const Dataset& dataset) {
  Truth t;
  const auto scene = dataset.scene(0);
  for (const auto& [im_id, camera] : scene->cameras) t.cam_from_world[im_id] = *camera.cam_from_world;
  t.gt0 = scene->gt.at(0);
  return t;
}

// Table pixels of frame 0 that a user would click and that are plainly visible in frame 1
// too: the measured depth there agrees with where the point should be.
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> tableCorrespondences(const Dataset& dataset, const Truth& truth) {
  const Frame f0 = dataset.loadFrame(0, 0), f1 = dataset.loadFrame(0, 1);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> out;
  const Rigid3d cam1_from_cam0 = truth.cam_from_world.at(1) * truth.cam_from_world.at(0).inverse();
  const std::vector<Eigen::Vector2d> grid{{140, 380}, {500, 390}, {320, 440}, {180, 300}, {470, 300}, {320, 350},
                                          {90, 430},  {560, 440}, {240, 400}, {400, 420}};
  for (const auto& px : grid) {
    const float z = f0.depth_mm.at<float>(static_cast<int>(px.y()), static_cast<int>(px.x()));
    if (!(z > 0.0f)) continue;
    const Intrinsics& k = f0.camera.intrinsics;
    const Eigen::Vector3d p0((px.x() - k.cx) * z / k.fx, (px.y() - k.cy) * z / k.fy, z);
    const Eigen::Vector3d p1 = cam1_from_cam0 * p0;
    const Eigen::Vector2d q = f1.camera.intrinsics.project(p1);
    if (q.x() < 20 || q.y() < 20 || q.x() > 620 || q.y() > 460) continue;
    const float z1 = f1.depth_mm.at<float>(static_cast<int>(std::lround(q.y())), static_cast<int>(std::lround(q.x())));
    if (!(z1 > 0.0f) || std::abs(z1 - p1.z()) > 8.0) continue;
    out.push_back({px, q});
  }
  return out;
}

// Three or more well-spread pixels inside the visible part of an instance in frame 0.
std::vector<Eigen::Vector2d> spreadPixelsOn(const cv::Mat& mask, int count) {
  cv::Mat inner;
  cv::erode(mask, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {9, 9}));
  std::vector<cv::Point> points;
  cv::findNonZero(inner, points);
  std::vector<Eigen::Vector2d> chosen;
  if (points.empty()) return chosen;
  chosen.push_back({points[points.size() / 2].x, points[points.size() / 2].y});
  while (static_cast<int>(chosen.size()) < count) {  // farthest-point sampling
    double best = -1.0;
    Eigen::Vector2d next;
    for (const auto& p : points) {
      double nearest = 1e30;
      for (const auto& c : chosen) nearest = std::min(nearest, (c - Eigen::Vector2d(p.x, p.y)).norm());
      if (nearest > best) {
        best = nearest;
        next = {p.x, p.y};
      }
    }
    chosen.push_back(next);
  }
  return chosen;
}

struct Studio {
  MainWindow window;
  AnnotationPanel* panel = nullptr;
  explicit Studio(const std::filesystem::path& root) {
    window.resize(1600, 1000);
    window.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&window));
    EXPECT_TRUE(window.openDataset(QString::fromStdString(root.string())));
    window.tabs()->setCurrentWidget(window.annotation());
    panel = window.annotation();
    QTest::qWait(200);  // layout, first render
  }
};

TEST(AnnotationPanel, KeypointClicksInTwoFramesFillTheResidualTablesAndRegisterTheFrames) {
  test::TempDir dir;
  generate(dir / "data");
  const auto dataset = Dataset::open(dir / "data");
  const Truth truth = truthOf(*dataset);
  auto pairs = tableCorrespondences(*dataset, truth);
  ASSERT_GE(pairs.size(), 4u);
  pairs.resize(std::min<size_t>(pairs.size(), 5));

  Studio studio(dir / "data");
  AnnotationPanel* panel = studio.panel;
  const annotation::AnnotationProject initial = panel->session()->project();
  panel->setTool(AnnotationPanel::Tool::kKeypoints);
  ASSERT_EQ(panel->currentImId(), 0);
  for (const auto& pair : pairs) clickImage(panel, pair.first);
  ASSERT_EQ(panel->session()->project().keypoints.size(), pairs.size());
  EXPECT_EQ(panel->keypointTable()->rowCount(), static_cast<int>(pairs.size()));
  // Sub-pixel positions as clicked, lifted from the depth.
  for (const auto& [id, keypoint] : panel->session()->project().keypoints) {
    const auto& o = keypoint.observations.at(0);
    EXPECT_LT((o.pixel - pairs[id - 1].first).norm(), 1.0);
    EXPECT_TRUE(o.lifted.has_value());
  }
  // Frame 1 has no clicks yet: nothing to show for it.
  EXPECT_EQ(cellText(table(panel, true), 1, 4), "-");

  studio.window.showFrameIndex(1);
  ASSERT_EQ(panel->currentImId(), 1);
  EXPECT_EQ(panel->activeKeypoint(), 1) << "in a new frame the first keypoint not clicked there is next";
  for (const auto& pair : pairs) clickImage(panel, pair.second);
  // The residual tables filled: frame 1 is solvable with residuals in mm and px; every
  // keypoint is used in both frames.
  QTableWidget* frames = table(panel, true);
  EXPECT_EQ(cellText(frames, 1, 1), "solvable");
  EXPECT_EQ(cellText(frames, 1, 2), QString::number(pairs.size()));
  bool ok = false;
  const double rmse_mm = cellText(frames, 1, 4).toDouble(&ok);
  EXPECT_TRUE(ok) << cellText(frames, 1, 4).toStdString();
  EXPECT_LT(rmse_mm, 4.0);
  cellText(frames, 1, 5).toDouble(&ok);
  EXPECT_TRUE(ok);
  for (int row = 0; row < panel->keypointTable()->rowCount(); ++row) EXPECT_EQ(cellText(table(panel, false), row, 2), "2");
  // The magnifier follows the cursor, at sub-pixel precision.
  const QPointF hover = panel->imageView()->widgetPosOfPosition({pairs[1].second.x(), pairs[1].second.y()});
  QTest::mouseMove(panel->imageView(), hover.toPoint());
  const QPointF magnified = panel->magnifier()->centre();
  EXPECT_LT(std::hypot(magnified.x() - pairs[1].second.x(), magnified.y() - pairs[1].second.y()), 1.0);
  EXPECT_EQ(magnified, panel->imageView()->imagePositionAt(hover.toPoint()));
  screenshot(&studio.window, "annotate-keypoints");
  std::printf("keypoint residuals of frame 1: %s mm, %s px\n", cellText(frames, 1, 4).toUtf8().constData(),
              cellText(frames, 1, 5).toUtf8().constData());

  // Shift+click removes the nearest click; undo brings it back.
  const auto before_remove = panel->session()->project();
  clickImage(panel, pairs[0].second, Qt::ShiftModifier);
  EXPECT_FALSE(panel->session()->project().keypoints.at(1).observations.contains(1));
  panel->session()->undoStack()->undo();
  EXPECT_TRUE(panel->session()->project() == before_remove);

  QTest::mouseClick(button(panel, "Register Frames"), Qt::LeftButton);
  const auto& cameras = panel->session()->project().cameras;
  ASSERT_EQ(cameras.size(), 2u);
  // The world is frame 0's camera: world_from_cam1 should be cam0_from_cam1 of the truth.
  const Rigid3d expected = truth.cam_from_world.at(0) * truth.cam_from_world.at(1).inverse();
  const Rigid3d& got = cameras.at(1).world_from_cam;
  const double t_err = (got.translation - expected.translation).norm();
  const double r_err = rotationDeg(got.rotation, expected.rotation);
  std::printf("frame 1 registered from %zu clicked keypoints: %.2f mm, %.3f deg from the truth\n", pairs.size(), t_err, r_err);
  EXPECT_LT(t_err, 6.0);
  EXPECT_LT(r_err, 0.6);
  EXPECT_EQ(cellText(frames, 1, 1), "keypoints");

  // Moving a click (the active keypoint clicked again) and changing the reference are edits too.
  panel->setActiveKeypoint(2);
  clickImage(panel, pairs[1].second + Eigen::Vector2d(2.0, 0.0));
  panel->setReferenceToCurrentFrame();
  // Every edit (clicks, removal, its undo, registration, move, reference) undone and redone
  // gives the exact states seen.
  QUndoStack* stack = panel->session()->undoStack();
  // The clicks, registration, moved click and reference (the removal was undone and then
  // replaced by the registration).
  ASSERT_EQ(stack->count(), 2 * static_cast<int>(pairs.size()) + 3);
  std::vector<annotation::AnnotationProject> seen(stack->count() + 1);
  seen[stack->count()] = panel->session()->project();
  for (int i = stack->count() - 1; i >= 0; --i) {
    stack->undo();
    seen[i] = panel->session()->project();
    EXPECT_FALSE(seen[i] == seen[i + 1]) << "edit " << i << " changed nothing";
  }
  EXPECT_TRUE(seen[0] == initial);
  for (int i = 1; i < static_cast<int>(seen.size()); ++i) {
    stack->redo();
    EXPECT_TRUE(panel->session()->project() == seen[i]) << "redo " << i;
  }
}

TEST(AnnotationPanel, PlaceByPointPairsPnpNudgesGizmoAndIcpWithExactUndoAndExport) {
  test::TempDir dir;
  generate(dir / "data");
  const auto dataset = Dataset::open(dir / "data");
  const Truth truth = truthOf(*dataset);
  Studio studio(dir / "data");
  AnnotationPanel* panel = studio.panel;
  AnnotationSession* session = panel->session();
  std::vector<annotation::AnnotationProject> states{session->project()};
  auto record = [&] { states.push_back(session->project()); };

  // The generator's cameras and instances, imported (the world is the generator's).
  ASSERT_TRUE(panel->importExistingAnnotations());
  record();
  ASSERT_EQ(session->project().cameras.size(), 3u);
  ASSERT_EQ(session->project().instances.size(), 2u);
  const int id = 1;
  const auto& imported = session->project().instances.at(id);
  const auto model = dataset->model(imported.obj_id);
  const double diameter = model->diameter();
  const Rigid3d world_from_model_true = imported.world_from_model;
  auto addOf = [&](int instance) {
    return eval::addError(model->vertices, session->project().instances.at(instance).world_from_model, world_from_model_true);
  };

  // Adding an instance puts it on the surface in the middle of the frame.
  const int added = panel->addInstance(2);
  record();
  ASSERT_EQ(added, 3);
  const auto middle = panel->camFromModel(added);
  ASSERT_TRUE(middle.has_value());
  EXPECT_GT(middle->translation.z(), 300.0);
  EXPECT_EQ(panel->selectedInstance(), added);
  panel->removeSelectedInstance();
  record();

  // A new object from a mesh file (an STL-like OBJ box in metres) is ready to place at once.
  {
    std::ofstream obj(dir / "box.obj");
    for (int i = 0; i < 8; ++i) obj << "v " << ((i & 1) ? 0.03 : -0.03) << ' ' << ((i & 2) ? 0.02 : -0.02) << ' ' << ((i & 4) ? 0.01 : -0.01) << '\n';
    obj << "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";
  }
  EXPECT_EQ(panel->addObjectModel("/nonexistent/mesh.obj", 1.0), 0);
  EXPECT_NE(panel->lastError().indexOf("mesh.obj"), -1) << panel->lastError().toStdString();
  const int new_object = panel->addObjectModel(QString::fromStdString((dir / "box.obj").string()), 1000.0);
  ASSERT_EQ(new_object, 3);
  const int box = panel->addInstance(new_object);
  record();
  ASSERT_GT(box, 0);
  panel->removeSelectedInstance();
  record();

  // Instance 1 placed again from 3 point pairs clicked by the user: on its mesh in the 3D
  // view, then at the same point of the scene in the colour image. It starts near the truth
  // (as after a rough drag) but 25 mm and 8 degrees off.
  const int placed = id;
  panel->selectInstance(placed);
  panel->setSelectedPoseNumerically(world_from_model_true.translation + Eigen::Vector3d(25, -10, 5),
                                    world_from_model_true.rotation.eulerAngles(0, 1, 2) * 180.0 / M_PI + Eigen::Vector3d(8, 0, 0));
  record();
  panel->setTool(AnnotationPanel::Tool::kPointPairs);
  QTest::qWait(100);
  const Frame f0 = dataset->loadFrame(0, 0);
  const Rigid3d cam_from_world = truth.cam_from_world.at(0);
  const Rigid3d cam_from_model_true = cam_from_world * world_from_model_true;
  // Where the true instance is visible in frame 0 (the user clicks what they see).
  const RenderResult seen = render(f0.camera.intrinsics, {{model.get(), cam_from_model_true}});
  cv::Mat visible = (seen.depth_mm > 0) & (cv::abs(seen.depth_mm - f0.depth_mm) < 6.0);
  const auto targets = spreadPixelsOn(visible, 4);
  ASSERT_EQ(targets.size(), 4u);
  // The model point the true instance shows at a target pixel.
  auto modelPointAt = [&](const Eigen::Vector2d& pixel) {
    const float z = seen.depth_mm.at<float>(static_cast<int>(pixel.y()), static_cast<int>(pixel.x()));
    const Intrinsics& k = f0.camera.intrinsics;
    const Eigen::Vector3d in_cam((pixel.x() - k.cx) * z / k.fx, (pixel.y() - k.cy) * z / k.fy, z);
    return Eigen::Vector3d(cam_from_model_true.inverse() * in_cam);
  };
  FrameView3d* view = panel->view3d();
  for (int i = 0; i < 3; ++i) {
    // The model point under this pixel, drawn where the (wrong) current pose puts it.
    const QPointF on_mesh = view->widgetPosOf(*panel->camFromModel(placed) * modelPointAt(targets[i]));
    QTest::mouseClick(view->vtkView(), Qt::LeftButton, {}, on_mesh.toPoint());
    const auto pick = view->pickAt(on_mesh.toPoint());
    ASSERT_EQ(panel->modelPicks().size(), static_cast<size_t>(i + 1))
        << "pick " << i << " at " << on_mesh.x() << "," << on_mesh.y() << " missed the mesh: "
        << (pick ? pick->mesh_index : -2) << " " << panel->lastError().toStdString();
    // The user clicks where the picked model point really is in the image.
    const Eigen::Vector3d picked_true = cam_from_model_true * panel->modelPicks().back();
    clickImage(panel, f0.camera.intrinsics.project(picked_true));
    ASSERT_EQ(panel->pendingPairs(), i + 1);
  }
  const double add_before = addOf(placed);
  QTest::mouseClick(button(panel, "Fit From Pairs"), Qt::LeftButton);
  record();
  const double add_pairs = addOf(placed);
  EXPECT_EQ(session->project().instances.at(placed).provenance, annotation::Provenance::kPointPairs);
  std::printf("point pairs: ADD %.1f mm -> %.2f mm (diameter %.0f mm)\n", add_before, add_pairs, diameter);
  EXPECT_LT(add_pairs, 0.05 * diameter);

  // ICP on this frame's points near the instance.
  QTest::mouseClick(button(panel, "ICP: This Frame"), Qt::LeftButton);
  ASSERT_TRUE(waitForPanelTask(panel)) << panel->lastError().toStdString();
  record();
  const double add_icp = addOf(placed);
  ASSERT_TRUE(panel->fitOf(placed).has_value());
  EXPECT_EQ(session->project().instances.at(placed).provenance, annotation::Provenance::kIcp);
  EXPECT_EQ(panel->instanceTable()->item(placed - 1, 2)->text(), "icp");
  std::printf("ICP (one frame): ADD %.2f mm, RMSE %.2f mm, inliers %.0f%%\n", add_icp, panel->fitOf(placed)->rmse_mm,
              100.0 * panel->fitOf(placed)->inlier_fraction);
  EXPECT_LT(add_icp, 0.02 * diameter);

  // Nudges: 3 mm along the camera's x and 2 degrees about its z, merged into one command.
  const int commands = session->undoStack()->count();
  const Rigid3d before_nudge = session->project().instances.at(placed).world_from_model;
  panel->nudgeSelected(0, 1.0, false);
  panel->nudgeSelected(0, 1.0, false);
  panel->nudgeSelected(0, 1.0, false);
  panel->nudgeSelected(2, 2.0, true);
  record();
  EXPECT_EQ(session->undoStack()->count(), commands + 1);
  const Eigen::Vector3d camera_x = cam_from_world.inverse().rotation.col(0);
  const Rigid3d after_nudge = session->project().instances.at(placed).world_from_model;
  EXPECT_NEAR(rotationDeg(before_nudge.rotation, after_nudge.rotation), 2.0, 1e-6);
  const Eigen::Vector3d centre = model->bboxCentre().cast<double>();
  EXPECT_NEAR(((after_nudge * centre) - (before_nudge * centre)).dot(camera_x), 3.0, 1e-6);
  // The keyboard does the same: a click gives the image view the focus, D moves 1 mm along
  // the camera's x (the step), Shift+D ten.
  clickImage(panel, {5.0, 5.0});  // the pick tools ignore a click that is not a model point
  const Rigid3d before_keys = session->project().instances.at(placed).world_from_model;
  QTest::keyClick(panel->imageView(), Qt::Key_D);
  QTest::keyClick(panel->imageView(), Qt::Key_D, Qt::ShiftModifier);
  const Rigid3d after_keys = session->project().instances.at(placed).world_from_model;
  EXPECT_NEAR((after_keys.translation - before_keys.translation).dot(camera_x), 11.0, 1e-6);
  EXPECT_EQ(session->undoStack()->count(), commands + 1);  // merged with the nudges before
  states.back() = session->project();
  // The overlay moved with it.
  panel->session()->undoStack()->undo();
  const QImage overlay_before = panel->imageView()->image();
  panel->session()->undoStack()->redo();
  EXPECT_NE(panel->imageView()->image(), overlay_before);

  // Drag the gizmo's centre handle in the 3D view with the mouse: the instance moves and the
  // overlay follows; the drag is one undoable edit.
  EXPECT_FALSE(panel->gizmo()->isAttached()) << "the pick tools hide the gizmo";
  panel->setTool(AnnotationPanel::Tool::kNavigate);
  ASSERT_TRUE(panel->gizmo()->isAttached());
  const int before_click = session->undoStack()->count();
  QTest::mouseClick(view->vtkView(), Qt::LeftButton, {}, panel->gizmo()->centreHandlePos().toPoint());
  EXPECT_EQ(session->undoStack()->count(), before_click) << "a click on the gizmo is no edit";
  VtkView* vtk = view->vtkView();
  const QPoint handle = panel->gizmo()->centreHandlePos().toPoint();
  const QImage before_drag = panel->imageView()->image();
  const Rigid3d pose_before_drag = session->project().instances.at(placed).world_from_model;
  QTest::mousePress(vtk, Qt::LeftButton, {}, handle);
  for (int step = 1; step <= 8; ++step) {
    QMouseEvent move(QEvent::MouseMove, QPointF(handle + QPoint(5 * step, 2 * step)), vtk->mapToGlobal(QPointF(handle + QPoint(5 * step, 2 * step))),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(vtk, &move);
  }
  QTest::mouseRelease(vtk, Qt::LeftButton, {}, handle + QPoint(40, 16));
  record();
  const Rigid3d pose_after_drag = session->project().instances.at(placed).world_from_model;
  const double dragged = (pose_after_drag.translation - pose_before_drag.translation).norm();
  std::printf("gizmo drag of 43 px moved the instance %.1f mm\n", dragged);
  EXPECT_GT(dragged, 5.0);
  EXPECT_LT(rotationDeg(pose_after_drag.rotation, pose_before_drag.rotation), 1e-6);
  EXPECT_EQ(session->undoStack()->text(session->undoStack()->index() - 1).toStdString(), "Drag #" + std::to_string(placed));
  EXPECT_NE(panel->imageView()->image(), before_drag);

  // PnP from 4 model points (clicked on the mesh) and where they are seen in the image.
  panel->setTool(AnnotationPanel::Tool::kImagePoints);
  for (int i = 0; i < 4; ++i) {
    const QPointF on_mesh = view->widgetPosOf(*panel->camFromModel(placed) * modelPointAt(targets[i]));
    QTest::mouseClick(vtk, Qt::LeftButton, {}, on_mesh.toPoint());
    ASSERT_EQ(panel->modelPicks().size(), static_cast<size_t>(i + 1));
    clickImage(panel, f0.camera.intrinsics.project(cam_from_model_true * panel->modelPicks().back()));
  }
  QTest::mouseClick(button(panel, "Solve PnP"), Qt::LeftButton);
  record();
  EXPECT_EQ(session->project().instances.at(placed).provenance, annotation::Provenance::kPnp);
  std::printf("PnP from 4 points: ADD %.2f mm\n", addOf(placed));
  EXPECT_LT(addOf(placed), 0.1 * diameter);

  // ICP on all frames lands it within 2% of the diameter.
  QTest::mouseClick(button(panel, "ICP: All Frames"), Qt::LeftButton);
  ASSERT_TRUE(waitForPanelTask(panel)) << panel->lastError().toStdString();
  record();
  std::printf("ICP (all frames): ADD %.2f mm\n", addOf(placed));
  EXPECT_LT(addOf(placed), 0.02 * diameter);
  if (std::getenv("LCHF_SCREENSHOT_DIR") != nullptr) {
    panel->setTool(AnnotationPanel::Tool::kNavigate);
    panel->selectInstance(placed);
    for (QCheckBox* box : panel->findChildren<QCheckBox*>()) box->setChecked(true);  // the fused cloud
    panel->view3d()->resetView();
    screenshot(&studio.window, "annotate-instances");
    panel->setTool(AnnotationPanel::Tool::kImagePoints);  // as before the shot
  }

  // The other kinds of edit: duplicate, remove.
  panel->selectInstance(placed);
  const int copy = panel->duplicateSelectedInstance();
  record();
  EXPECT_EQ(session->project().instances.at(copy).provenance, annotation::Provenance::kPropagated);
  panel->removeSelectedInstance();
  record();
  EXPECT_FALSE(session->project().instances.contains(copy));

  // Every edit undone gives the exact previous state; redone, the exact next one.
  const int n = session->undoStack()->index();
  for (int i = 0; i < session->undoStack()->count(); ++i) std::printf("  edit %d: %s\n", i, session->undoStack()->text(i).toUtf8().constData());
  ASSERT_EQ(n + 1, static_cast<int>(states.size()));
  for (int i = n - 1; i >= 0; --i) {
    session->undoStack()->undo();
    EXPECT_TRUE(session->project() == states[i]) << "undo to state " << i;
  }
  for (int i = 1; i <= n; ++i) {
    session->undoStack()->redo();
    EXPECT_TRUE(session->project() == states[i]) << "redo to state " << i;
  }

  // Export: a complete BOP scene whose ground truth has the placed instance.
  const auto out = dir / "exported" / "000000";
  ASSERT_TRUE(panel->exportScene(QString::fromStdString(out.string())));
  ASSERT_TRUE(waitForPanelTask(panel)) << panel->lastError().toStdString();
  const SceneGt gt = bop::readSceneGt(out / "scene_gt.json");
  ASSERT_EQ(gt.size(), 3u);
  ASSERT_EQ(gt.at(0).size(), 2u);  // instance 1, placed again, and instance 2
  const Rigid3d exported = gt.at(0)[0].cam_from_model;
  EXPECT_LT(eval::addError(model->vertices, exported, cam_from_model_true), 0.02 * diameter);
  EXPECT_TRUE(std::filesystem::exists(out / "mask_visib" / "000002_000001.png"));
}

// Run as a child process by the test below: the studio with the annotation tab, a few edits
// by mouse, then it waits to be killed.
TEST(AnnotationPanelChild, EditsThenWaitsToBeKilled) {
  const char* root = std::getenv("LCHF_PANEL_CHILD_DATASET");
  if (root == nullptr) GTEST_SKIP() << "only run as the child of KilledStudioGivesItsWorkBack";
  Studio studio(root);
  AnnotationPanel* panel = studio.panel;
  panel->setTool(AnnotationPanel::Tool::kKeypoints);
  panel->session()->setAutosaveInterval(60000);  // only the after-every-edit autosaves count
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(150, 380), Eigen::Vector2d(480, 390), Eigen::Vector2d(320, 430)}) clickImage(panel, p);
  QTest::mouseClick(button(panel, "Add"), Qt::LeftButton);
  QTest::qWait(50);
  std::printf("EDITED %zu %zu\n", panel->session()->project().keypoints.size(), panel->session()->project().instances.size());
  std::fflush(stdout);
  QThread::sleep(60);
}

TEST(AnnotationPanel, KilledStudioGivesItsWorkBack) {
  test::TempDir dir;
  generate(dir / "data");
  QProcess child;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("LCHF_PANEL_CHILD_DATASET", QString::fromStdString((dir / "data").string()));
  child.setProcessEnvironment(env);
  child.start(QCoreApplication::applicationFilePath(), {"--gtest_filter=AnnotationPanelChild.*"});
  ASSERT_TRUE(child.waitForStarted(10000));
  QByteArray out;
  while (!out.contains("EDITED") && child.waitForReadyRead(60000)) out += child.readAllStandardOutput();
  ASSERT_TRUE(out.contains("EDITED 3 1")) << out.toStdString();
  child.kill();  // SIGKILL: no destructor, no save
  child.waitForFinished(10000);

  Studio studio(dir / "data");
  AnnotationPanel* panel = studio.panel;
  EXPECT_TRUE(panel->session()->project().keypoints.empty());  // never saved
  ASSERT_TRUE(panel->restoreButton()->isVisible());
  QTest::mouseClick(panel->restoreButton(), Qt::LeftButton);
  const auto& project = panel->session()->project();
  ASSERT_EQ(project.keypoints.size(), 3u);
  EXPECT_LT((project.keypoints.at(2).observations.at(0).pixel - Eigen::Vector2d(480, 390)).norm(), 1.0);
  EXPECT_EQ(project.instances.size(), 1u);
  EXPECT_FALSE(panel->restoreButton()->isVisible());
  panel->session()->undoStack()->undo();  // the recovery itself is undoable
  EXPECT_TRUE(panel->session()->project().keypoints.empty());
}

}  // namespace
}  // namespace lchf::widgets
