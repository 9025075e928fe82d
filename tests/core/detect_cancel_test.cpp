// Ctrl+C stops `lchf detect` inside a frame (between its objects and rounds), and the results of
// the frames done are written as a complete file.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "dataset/dataset.h"
#include "lchf/forest_io.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf {
namespace fs = std::filesystem;

TEST(DetectCommand, CtrlCStopsWithinTheFrameAndWritesTheFramesDone) {
  test::TempDir dir;
  synth::SceneGeneratorOptions scenes;
  scenes.object_ids = {4};
  scenes.frames_per_scene = 8;
  scenes.instances_per_object = 2;
  scenes.seed = 3;
  synth::generateDataset(dir / "set", scenes);
  const auto dataset = Dataset::open(dir / "set");
  detector::saveForest(dir / "joystick.lchf", test::smallForest(*dataset->model(4), 4));
  // The default (accurate) detector takes seconds per frame; SIGINT after three seconds, by
  // `timeout`, as a terminal's Ctrl+C would send it.
  const fs::path csv = dir / "out.csv", log = dir / "log.txt";
  const std::string command = "timeout -s INT 3 " + std::string(LCHF_LCHF_BINARY) + " detect --dataset " +
                              (dir / "set").string() + " --forest " + (dir / "joystick.lchf").string() + " --out " +
                              csv.string() + " > " + log.string() + " 2>&1";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(WIFEXITED(status));
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("cancelled after"), std::string::npos) << text;
  // The log is a file, not a terminal: the progress comes as whole lines, no carriage returns.
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  EXPECT_NE(text.find("detecting 0/8 (0%)"), std::string::npos) << text;
  // A complete results file (its header at least) for the frames done.
  ASSERT_TRUE(fs::exists(csv));
  std::ifstream results(csv);
  std::string header;
  std::getline(results, header);
  EXPECT_EQ(header.rfind("scene_id,im_id,obj_id", 0), 0u) << header;
  // Stopped inside the first frames, not after all eight (generous for sanitizer builds).
  EXPECT_LT(seconds, 60.0);
}

}  // namespace lchf
