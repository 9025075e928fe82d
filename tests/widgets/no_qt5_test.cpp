// Qt5 and Qt6 cannot share a process; Debian's VTK Qt module and OpenCV's highgui would bring
// Qt5 in. These tests fail if any libQt5 is mapped into the running GUI process or linked into
// the studio binary.
#include <gtest/gtest.h>

#include <QApplication>
#include <cstdio>
#include <fstream>
#include <string>

#include "main_window.h"

TEST(NoQt5, NotMappedIntoTheRunningStudioProcess) {
  lchf::widgets::MainWindow window;  // instantiate everything the studio links
  window.show();
  QApplication::processEvents();
  std::ifstream maps("/proc/self/maps");
  std::string line;
  int qt6_lines = 0;
  while (std::getline(maps, line)) {
    EXPECT_EQ(line.find("libQt5"), std::string::npos) << line;
    if (line.find("libQt6") != std::string::npos) ++qt6_lines;
  }
  EXPECT_GT(qt6_lines, 0);  // the check itself works: Qt6 is there
}

TEST(NoQt5, NotLinkedIntoTheStudioBinary) {
  const std::string command = std::string("ldd ") + LCHF_STUDIO_BINARY;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[512];
  std::string out;
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  EXPECT_NE(out.find("libQt6Widgets"), std::string::npos) << out;
  EXPECT_EQ(out.find("libQt5"), std::string::npos) << out;
}
