// Widget test main: one QApplication for all tests, with settings and the disk cache
// (lchf/pose_search_cache.h) kept away from the user's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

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
  const std::filesystem::path cache =
      std::filesystem::temp_directory_path() / ("lchf_widget_test_cache_" + std::to_string(::getpid()));
  ::setenv("LCHF_CACHE_DIR", cache.c_str(), 1);
  const int result = RUN_ALL_TESTS();
  std::error_code ignored;
  std::filesystem::remove_all(cache, ignored);
  return result;
}
