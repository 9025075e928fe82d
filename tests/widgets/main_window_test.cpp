// Drives the real studio window on ../shared/data/lmo_scene2_rgb (skipped when absent).
#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QTest>

#include "frame_view_3d.h"
#include "image_view.h"
#include "main_window.h"
#include "test_support.h"
#include "vtk_view.h"

namespace lchf::widgets {
namespace {

QImage grab3d(FrameView3d* view) {
  for (int i = 0; i < 5; ++i) {
    QApplication::processEvents();
    QTest::qWait(50);
  }
  return view->vtkView()->grabFramebuffer();
}

long differingPixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return -1;
  const QImage a32 = a.convertToFormat(QImage::Format_RGB32), b32 = b.convertToFormat(QImage::Format_RGB32);
  long n = 0;
  for (int y = 0; y < a32.height(); ++y)
    for (int x = 0; x < a32.width(); ++x) n += a32.pixel(x, y) != b32.pixel(x, y);
  return n;
}

}  // namespace

TEST(MainWindow, ErrorOnBadDatasetIsShownNotThrown) {
  test::TempDir dir;
  MainWindow window;
  EXPECT_FALSE(window.openDataset(QString::fromStdString((dir / "missing").string())));
  EXPECT_TRUE(window.lastError().contains("dataset folder not found")) << window.lastError().toStdString();
}

TEST(MainWindow, ShowsLmoFrameWithOverlayAnd3dMeshes) {
  const auto root = test::lmoDataset();
  if (root.empty()) GTEST_SKIP() << "needs ../shared/data/lmo_scene2_rgb, which is absent";
  MainWindow window;
  window.resize(1200, 800);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  const QImage empty_3d = grab3d(window.view3d());

  ASSERT_TRUE(window.openDataset(QString::fromStdString(root.string())));
  EXPECT_EQ(window.frameCount(), 24);
  // Step to a frame with the keyboard, as a user would.
  QTest::keyClick(&window, Qt::Key_Right);
  QTest::keyClick(&window, Qt::Key_Right);
  QTest::keyClick(&window, Qt::Key_Right);
  EXPECT_EQ(window.frameIndex(), 3);
  ASSERT_TRUE(window.currentFrame().has_value());
  const Frame& frame = *window.currentFrame();

  // The overlay is drawn exactly where the projected meshes are, and nowhere else.
  const QImage shown = window.colourView()->image().convertToFormat(QImage::Format_RGB888);
  ASSERT_EQ(shown.width(), frame.colour.cols);
  const cv::Mat& ids = window.instanceIds();
  long covered = 0, changed_inside = 0, changed_outside = 0;
  for (int y = 0; y < frame.colour.rows; ++y) {
    for (int x = 0; x < frame.colour.cols; ++x) {
      const cv::Vec3b bgr = frame.colour.at<cv::Vec3b>(y, x);
      const QColor c = shown.pixelColor(x, y);
      const bool changed = c.red() != bgr[2] || c.green() != bgr[1] || c.blue() != bgr[0];
      if (ids.at<uint16_t>(y, x) > 0) {
        ++covered;
        changed_inside += changed;
      } else {
        changed_outside += changed;
      }
    }
  }
  EXPECT_GT(covered, 5000);
  EXPECT_GT(changed_inside, covered * 95 / 100);
  EXPECT_EQ(changed_outside, 0);

  // Hiding an object removes its overlay.
  window.setObjectVisible(frame.gt[0].obj_id, false);
  const QImage hidden = window.colourView()->image().convertToFormat(QImage::Format_RGB888);
  EXPECT_GT(differingPixels(shown, hidden), 100);
  window.setObjectVisible(frame.gt[0].obj_id, true);

  // The 3D view draws the meshes: pixels differ from the empty view. The reset frames the
  // meshes by the view's height, and the docked view is wide: they cover a few percent of it.
  window.view3d()->resetView();
  const QImage with_meshes = grab3d(window.view3d());
  ASSERT_EQ(with_meshes.size(), empty_3d.size());
  EXPECT_GT(differingPixels(with_meshes, empty_3d), with_meshes.width() * with_meshes.height() / 100);

  // A mouse drag orbits the camera and changes the picture.
  VtkView* vtk = window.view3d()->vtkView();
  const QPoint centre = vtk->rect().center();
  QTest::mousePress(vtk, Qt::LeftButton, Qt::NoModifier, centre);
  for (int i = 1; i <= 10; ++i) {
    QMouseEvent move(QEvent::MouseMove, QPointF(centre + QPoint(8 * i, 3 * i)), vtk->mapToGlobal(QPointF(centre + QPoint(8 * i, 3 * i))),
                     Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(vtk, &move);
  }
  QTest::mouseRelease(vtk, Qt::LeftButton, Qt::NoModifier, centre + QPoint(80, 30));
  const QImage rotated = grab3d(window.view3d());
  EXPECT_GT(differingPixels(rotated, with_meshes), 1000);
}

}  // namespace lchf::widgets
