// Widget test main: one QApplication for all tests, with settings kept away from the user's.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>

#include "vtk_view.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  lchf::widgets::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("LCHF Studio Tests");
  QApplication::setApplicationName("widget_tests");
  QSettings().clear();  // every run starts from the default layout
  return RUN_ALL_TESTS();
}
