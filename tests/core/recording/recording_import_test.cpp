// Importing RGB-D recordings (recording/recording_source.h, camera_calibration.h,
// recording_import.h): a generated sequence written out in the TUM RGB-D layout (jittered
// timestamps, colour frames without a depth partner, TUM's 5000 units per metre, a ROS
// camera_info file), as paired folders (JPEG colour, an OpenCV calibration file) and as a
// single pair, imported into BOP scenes equal to the source; and every bad input of issue 19
// refused with a message naming the file, leaving nothing behind.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "annotation/project.h"
#include "dataset/bop_json.h"
#include "dataset/dataset.h"
#include "dataset/images.h"
#include "dataset/json_fields.h"
#include "recording/camera_calibration.h"
#include "recording/recording_import.h"
#include "recording/recording_source.h"
#include "synth/scene_generator.h"
#include "cli_runner.h"
#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf::recording {
namespace {
namespace fs = std::filesystem;

constexpr double kTumDepthScale = 0.2;  // mm per unit: 5000 units per metre

struct Source {
  std::vector<cv::Mat> colour;    // BGR
  std::vector<cv::Mat> depth_mm;  // as the recording stores it (quantised to its units)
  Intrinsics intrinsics;
  std::vector<Rigid3d> true_cam_from_world;
};

// A generated 8-frame handheld sequence, loaded once.
const Source& generated() {
  static const Source source = [] {
    test::TempDir dir;
    synth::SceneGeneratorOptions options;
    options.object_ids = {1, 2};
    options.instances_per_object = 1;
    options.frames_per_scene = 8;
    options.seed = 11;
    synth::generateDataset(dir / "data", options);
    const auto dataset = Dataset::open(dir / "data");
    Source s;
    for (int im_id : dataset->scene(0)->imageIds()) {
      const Frame f = dataset->loadFrame(0, im_id);
      cv::Mat units;
      f.depth_mm.convertTo(units, CV_16U, 1.0 / kTumDepthScale);
      cv::Mat mm;
      units.convertTo(mm, CV_32F, kTumDepthScale);
      s.colour.push_back(f.colour), s.depth_mm.push_back(mm), s.intrinsics = f.camera.intrinsics;
      s.true_cam_from_world.push_back(*f.camera.cam_from_world);
    }
    return s;
  }();
  return source;
}

void writeRawDepth(const fs::path& path, const cv::Mat& depth_mm) {
  cv::Mat units;
  depth_mm.convertTo(units, CV_16U, 1.0 / kTumDepthScale);
  fs::create_directories(path.parent_path());
  ASSERT_TRUE(cv::imwrite(path.string(), units));
}

void writeRosCalibration(const fs::path& path, const Intrinsics& k, const std::string& distortion = "0, 0, 0, 0, 0") {
  char text[1024];
  std::snprintf(text, sizeof text,
                "image_width: %d\nimage_height: %d\ncamera_name: generated\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
                "  data: [%.4f, 0, %.4f, 0, %.4f, %.4f, 0, 0, 1]\ndistortion_model: plumb_bob\n"
                "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [%s]\n",
                k.width, k.height, k.fx, k.cx, k.fy, k.cy, distortion.c_str());
  test::writeText(path, text);
}

// The TUM layout: colour at 30 Hz, depth stamped a few milliseconds off each, and two colour
// frames with no depth near them.
struct TumRecording {
  fs::path dir;
  std::vector<double> colour_times;  // of the frames that have a depth partner
};
TumRecording writeTum(const fs::path& dir, const Source& s) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.008, 0.008);
  std::string rgb_list = "# color images\n# file: 'generated'\n# timestamp filename\n";
  std::string depth_list = "# depth maps\n# timestamp filename\n";
  TumRecording out{dir, {}};
  double t = 1305031102.0;
  for (size_t i = 0; i < s.colour.size(); ++i) {
    char stamp[32], depth_stamp[32];
    std::snprintf(stamp, sizeof stamp, "%.6f", t);
    std::snprintf(depth_stamp, sizeof depth_stamp, "%.6f", t + jitter(rng));
    fs::create_directories(dir / "rgb");
    cv::imwrite((dir / "rgb" / (std::string(stamp) + ".png")).string(), s.colour[i]);
    writeRawDepth(dir / "depth" / (std::string(depth_stamp) + ".png"), s.depth_mm[i]);
    rgb_list += std::string(stamp) + " rgb/" + stamp + ".png\n";
    depth_list += std::string(depth_stamp) + " depth/" + depth_stamp + ".png\n";
    out.colour_times.push_back(std::stod(stamp));
    t += 1.0 / 30.0;
    if (i == 2 || i == 5) {  // a colour frame the depth stream missed
      std::snprintf(stamp, sizeof stamp, "%.6f", t);
      cv::imwrite((dir / "rgb" / (std::string(stamp) + ".png")).string(), s.colour[i]);
      rgb_list += std::string(stamp) + " rgb/" + stamp + ".png\n";
      t += 1.0 / 30.0;
    }
  }
  test::writeText(dir / "rgb.txt", rgb_list);
  test::writeText(dir / "depth.txt", depth_list);
  writeRosCalibration(dir / "camera_info.yaml", s.intrinsics);
  return out;
}

ImportOptions optionsFor(const fs::path& dataset, const fs::path& calibration) {
  ImportOptions o;
  o.dataset = dataset;
  o.calibration = calibration;
  o.depth_scale_mm = kTumDepthScale;
  return o;
}

void expectSameImage(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << what;
}

TEST(RecordingImport, ATumRecordingBecomesABopSceneEqualToTheSource) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  const RecordingListing listing = listRecording({tum.dir});
  EXPECT_EQ(listing.layout, "tum");
  ASSERT_EQ(listing.frames.size(), s.colour.size());
  EXPECT_EQ(listing.unpaired.size(), 2u);  // the two colour frames without depth
  for (const std::string& u : listing.unpaired) EXPECT_NE(u.find("no depth image within 0.020 s"), std::string::npos) << u;

  const ImportSummary summary = importRecording(listing, optionsFor(dir / "bop", tum.dir / "camera_info.yaml"));
  EXPECT_TRUE(summary.new_dataset);
  EXPECT_EQ(summary.scene_id, 0);
  EXPECT_EQ(summary.frames, static_cast<int>(s.colour.size()));
  EXPECT_EQ(summary.skipped.size(), 2u);
  EXPECT_FALSE(summary.undistorted);

  const auto dataset = Dataset::open(dir / "bop");
  ASSERT_EQ(dataset->sceneIds(), std::vector<int>{0});
  const auto scene = dataset->scene(0);
  ASSERT_EQ(scene->imageIds().size(), s.colour.size());
  EXPECT_FALSE(scene->hasGt());
  for (int im_id : scene->imageIds()) {
    const Frame f = dataset->loadFrame(0, im_id);
    const Intrinsics& k = f.camera.intrinsics;
    EXPECT_NEAR(k.fx, s.intrinsics.fx, 1e-4);
    EXPECT_NEAR(k.fy, s.intrinsics.fy, 1e-4);
    EXPECT_NEAR(k.cx, s.intrinsics.cx, 1e-4);
    EXPECT_NEAR(k.cy, s.intrinsics.cy, 1e-4);
    EXPECT_DOUBLE_EQ(f.camera.depth_scale, kTumDepthScale);
    expectSameImage(f.colour, s.colour[im_id], "colour " + std::to_string(im_id));
    expectSameImage(f.depth_mm, s.depth_mm[im_id], "depth " + std::to_string(im_id));
  }
  // Where every image came from.
  const auto sources = json_fields::parseFile(scene->layout.dir / "scene_source.json");
  EXPECT_EQ(sources.at("layout"), "tum");
  EXPECT_NEAR(sources.at("frames").at("3").at("timestamp").get<double>(), tum.colour_times[3], 1e-6);
  EXPECT_EQ(sources.at("skipped").size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "bop" / "camera.json"));
  EXPECT_TRUE(dataset->validate().empty());
}

TEST(RecordingImport, PairedFoldersWithJpegColourAndAnOpenCvCalibrationImportIntoTheNextScene) {
  const Source& s = generated();
  test::TempDir dir;
  // A first scene from the TUM recording, then the folders as the second.
  const TumRecording tum = writeTum(dir / "tum", s);
  importRecording(listRecording({tum.dir}), optionsFor(dir / "bop", tum.dir / "camera_info.yaml"));
  const fs::path rec = dir / "folders";
  fs::create_directories(rec / "color");
  for (size_t i = 0; i < 4; ++i) {
    cv::imwrite((rec / "color" / ("frame" + std::to_string(i * 5) + ".jpg")).string(), s.colour[i]);
    writeRawDepth(rec / "depth" / ("frame" + std::to_string(i * 5) + ".png"), s.depth_mm[i]);
  }
  writeRawDepth(rec / "depth" / "frame99.png", s.depth_mm[0]);  // no colour of that name
  {
    cv::FileStorage fs((rec / "calibration.yml").string(), cv::FileStorage::WRITE);
    fs << "image_width" << s.intrinsics.width << "image_height" << s.intrinsics.height;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(s.intrinsics.fx, 0, s.intrinsics.cx, 0, s.intrinsics.fy, s.intrinsics.cy, 0, 0, 1));
    fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  }
  const CameraCalibration c = readCameraCalibration(rec / "calibration.yml");
  EXPECT_DOUBLE_EQ(c.intrinsics.fx, s.intrinsics.fx);
  EXPECT_EQ(c.intrinsics.width, s.intrinsics.width);
  const RecordingListing listing = listRecording({rec});
  EXPECT_EQ(listing.layout, "folders");
  ASSERT_EQ(listing.frames.size(), 4u);
  EXPECT_EQ(listing.frames[1].name, "color/frame5.jpg");  // in natural order: 5 before 10
  EXPECT_EQ(listing.frames[2].name, "color/frame10.jpg");
  ASSERT_EQ(listing.unpaired.size(), 1u);
  EXPECT_NE(listing.unpaired[0].find("frame99.png"), std::string::npos);

  const ImportSummary summary = importRecording(listing, optionsFor(dir / "bop", rec / "calibration.yml"));
  EXPECT_FALSE(summary.new_dataset);
  EXPECT_EQ(summary.scene_id, 1);
  const auto dataset = Dataset::open(dir / "bop");
  EXPECT_EQ(dataset->sceneIds(), (std::vector<int>{0, 1}));
  // The JPEG is the recording's own file, byte for byte.
  EXPECT_EQ(readFile(dir / "bop" / "test" / "000001" / "rgb" / "000002.jpg"), readFile(rec / "color" / "frame10.jpg"));
  expectSameImage(dataset->loadFrame(1, 2).depth_mm, s.depth_mm[2], "depth");
  // The scene is there now: importing onto it again is refused, and changes nothing.
  ImportOptions again = optionsFor(dir / "bop", rec / "calibration.yml");
  again.scene_id = 1;
  EXPECT_DATA_ERROR(importRecording(listing, again), ErrorKind::kInvalidValue, "000001");
}

TEST(RecordingImport, ASinglePairWithIntrinsicsGivenAsNumbers) {
  const Source& s = generated();
  test::TempDir dir;
  cv::imwrite((dir / "c.png").string(), s.colour[0]);
  writeRawDepth(dir / "d.png", s.depth_mm[0]);
  ImportOptions o;
  o.dataset = dir / "bop";
  o.fx = s.intrinsics.fx, o.fy = s.intrinsics.fy, o.cx = s.intrinsics.cx, o.cy = s.intrinsics.cy;
  o.depth_scale_mm = kTumDepthScale;
  const ImportSummary summary = importRecording(listRecording({dir / "c.png", dir / "d.png"}), o);
  EXPECT_EQ(summary.frames, 1);
  EXPECT_EQ(summary.intrinsics_from, "the options");
  const Frame f = Dataset::open(dir / "bop")->loadFrame(0, 0);
  expectSameImage(f.colour, s.colour[0], "colour");
  EXPECT_EQ(f.camera.intrinsics.width, s.colour[0].cols);
}

TEST(RecordingImport, KeyframesEveryNthAndBlurredFramesDropped) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  // Blur the colour of the frame at index 4 in place.
  const RecordingListing listing = listRecording({tum.dir});
  cv::Mat blurred;
  cv::GaussianBlur(s.colour[4], blurred, cv::Size(0, 0), 4.0);
  cv::imwrite(listing.frames[4].colour.string(), blurred);
  ImportOptions o = optionsFor(dir / "bop", tum.dir / "camera_info.yaml");
  o.every = 2;  // frames 0, 2, 4, 6
  o.min_sharpness = 0.5;
  const ImportSummary summary = importRecording(listing, o);
  EXPECT_EQ(summary.frames, 3);  // frame 4 was blurred
  bool reported = false;
  for (const std::string& why : summary.skipped) reported |= why.find("blurred") != std::string::npos;
  EXPECT_TRUE(reported);
  const auto dataset = Dataset::open(dir / "bop");
  expectSameImage(dataset->loadFrame(0, 2).colour, s.colour[6], "the third frame kept is the recording's seventh");
}

TEST(RecordingImport, KeyframesByCameraMotionKeepFramesTheCameraMovedEnoughTo) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  ImportOptions o = optionsFor(dir / "bop", tum.dir / "camera_info.yaml");
  o.min_motion_mm = 200.0;
  const ImportSummary summary = importRecording(listRecording({tum.dir}), o);
  EXPECT_GE(summary.frames, 2);
  EXPECT_LT(summary.frames, static_cast<int>(s.colour.size()));
  // Which source frames were kept (by their colour), and the true motion between them.
  const auto dataset = Dataset::open(dir / "bop");
  std::vector<size_t> kept;
  for (int im_id : dataset->scene(0)->imageIds()) {
    const cv::Mat colour = dataset->loadFrame(0, im_id).colour;
    for (size_t i = 0; i < s.colour.size(); ++i) {
      if (cv::norm(colour, s.colour[i], cv::NORM_INF) == 0.0) kept.push_back(i);
    }
  }
  ASSERT_EQ(static_cast<int>(kept.size()), summary.frames);
  EXPECT_EQ(kept.front(), 0u);
  std::printf("[ keyframes ] %d of %zu frames kept at 200 mm of camera motion\n", summary.frames, s.colour.size());
  for (size_t n = 1; n < kept.size(); ++n) {
    const Rigid3d motion = s.true_cam_from_world[kept[n - 1]] * s.true_cam_from_world[kept[n]].inverse();
    EXPECT_GE(motion.translation.norm(), 190.0) << "frames " << kept[n - 1] << " and " << kept[n];
    // ... and the frame before it had not moved that far yet.
    const Rigid3d short_of = s.true_cam_from_world[kept[n - 1]] * s.true_cam_from_world[kept[n] - 1].inverse();
    if (kept[n] - 1 > kept[n - 1]) {
      EXPECT_LT(short_of.translation.norm(), 210.0);
    }
  }
  size_t moved_too_little = 0;
  for (const std::string& why : summary.skipped) moved_too_little += why.find("moved too little") != std::string::npos;
  EXPECT_EQ(moved_too_little, s.colour.size() - kept.size());
}

TEST(RecordingImport, LensDistortionIsRemovedFromColourAndDepthAlike) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  writeRosCalibration(tum.dir / "distorted.yaml", s.intrinsics, "0.2624, -0.9531, -0.0054, 0.0026, 1.1633");  // TUM fr1's
  const ImportSummary summary = importRecording(listRecording({tum.dir}), optionsFor(dir / "bop", tum.dir / "distorted.yaml"));
  EXPECT_TRUE(summary.undistorted);
  const Frame f = Dataset::open(dir / "bop")->loadFrame(0, 0);
  EXPECT_GT(cv::norm(f.colour, s.colour[0], cv::NORM_L1), 0.0);
  // Depth is resampled, never blended: every imported depth is one of the source's values.
  cv::Mat source_units, units;
  s.depth_mm[0].convertTo(source_units, CV_16U, 1.0 / kTumDepthScale);
  f.depth_mm.convertTo(units, CV_16U, 1.0 / kTumDepthScale);
  std::set<uint16_t> values(source_units.begin<uint16_t>(), source_units.end<uint16_t>());
  long foreign = 0;
  for (auto it = units.begin<uint16_t>(); it != units.end<uint16_t>(); ++it) foreign += *it != 0 && !values.count(*it);
  EXPECT_EQ(foreign, 0);
}

// Every failure leaves the dataset as it was: here, not created at all.
void expectNothingWritten(const fs::path& dir) {
  EXPECT_FALSE(fs::exists(dir / "bop"));
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".bop.import"), std::string::npos) << e.path();
  }
}

TEST(RecordingImport, BadRecordingsAreRefusedNamingTheFileAndLeaveNothingBehind) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  const fs::path yaml = tum.dir / "camera_info.yaml";
  const RecordingListing listing = listRecording({tum.dir});

  // A missing image.
  fs::remove(listing.frames[3].depth);
  EXPECT_DATA_ERROR(importRecording(listing, optionsFor(dir / "bop", yaml)), ErrorKind::kMissingFile, listing.frames[3].depth.filename().string());
  expectNothingWritten(dir.path());
  // ... skipped and reported with keep_going.
  ImportOptions keep = optionsFor(dir / "bop", yaml);
  keep.keep_going = true;
  const ImportSummary kept = importRecording(listing, keep);
  EXPECT_EQ(kept.frames, static_cast<int>(listing.frames.size()) - 1);
  EXPECT_NE(kept.skipped.back().find("image not found"), std::string::npos) << kept.skipped.back();
  fs::remove_all(dir / "bop");
  writeRawDepth(listing.frames[3].depth, s.depth_mm[3]);

  // 8-bit depth.
  cv::Mat eight;
  s.depth_mm[2].convertTo(eight, CV_8U, 0.1);
  cv::imwrite(listing.frames[2].depth.string(), eight);
  EXPECT_DATA_ERROR(importRecording(listing, optionsFor(dir / "bop", yaml)), ErrorKind::kBadImage, listing.frames[2].depth.filename().string());
  expectNothingWritten(dir.path());
  writeRawDepth(listing.frames[2].depth, s.depth_mm[2]);

  // Colour and depth of different sizes.
  cv::Mat small;
  cv::resize(s.colour[1], small, cv::Size(320, 240));
  cv::imwrite(listing.frames[1].colour.string(), small);
  EXPECT_DATA_ERROR(importRecording(listing, optionsFor(dir / "bop", yaml)), ErrorKind::kBadImage, listing.frames[1].depth.filename().string());
  expectNothingWritten(dir.path());
  cv::imwrite(listing.frames[1].colour.string(), s.colour[1]);

  // A corrupt image.
  test::writeText(listing.frames[0].colour, "not a png");
  EXPECT_DATA_ERROR(importRecording(listing, optionsFor(dir / "bop", yaml)), ErrorKind::kBadImage, listing.frames[0].colour.filename().string());
  expectNothingWritten(dir.path());
  cv::imwrite(listing.frames[0].colour.string(), s.colour[0]);

  // No intrinsics.
  ImportOptions none;
  none.dataset = dir / "bop";
  EXPECT_THROW(importRecording(listing, none), std::invalid_argument);
  expectNothingWritten(dir.path());

  // A calibration for other images.
  Intrinsics other = s.intrinsics;
  other.width = 1280, other.height = 720;
  writeRosCalibration(tum.dir / "hd.yaml", other);
  EXPECT_DATA_ERROR(importRecording(listing, optionsFor(dir / "bop", tum.dir / "hd.yaml")), ErrorKind::kBadImage, "hd.yaml");
  expectNothingWritten(dir.path());

  // Calibration files that are not.
  test::writeText(tum.dir / "empty.yaml", "camera_name: x\n");
  EXPECT_DATA_ERROR(readCameraCalibration(tum.dir / "empty.yaml"), ErrorKind::kMissingField, "empty.yaml");
  test::writeText(tum.dir / "short.yaml", "camera_matrix:\n  rows: 2\n  cols: 2\n  data: [1, 0, 0, 1]\n");
  EXPECT_DATA_ERROR(readCameraCalibration(tum.dir / "short.yaml"), ErrorKind::kWrongCount, "short.yaml");
  test::writeText(tum.dir / "fisheye.yaml", "camera_matrix:\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                                            "distortion_model: equidistant\ndistortion_coefficients:\n  data: [0.1, 0.01, 0, 0]\n");
  EXPECT_DATA_ERROR(readCameraCalibration(tum.dir / "fisheye.yaml"), ErrorKind::kInvalidValue, "fisheye.yaml");
  EXPECT_DATA_ERROR(readCameraCalibration(tum.dir / "missing.yaml"), ErrorKind::kMissingFile, "missing.yaml");

  // Timestamps that do not pair, and list lines that are not "timestamp file".
  std::string shifted = "# depth\n";
  for (size_t i = 0; i < listing.frames.size(); ++i) shifted += std::to_string(1.0e9 + i) + " depth/x.png\n";
  test::writeText(tum.dir / "depth.txt", shifted);
  EXPECT_DATA_ERROR(listRecording({tum.dir}), ErrorKind::kInvalidValue, "rgb.txt");
  test::writeText(tum.dir / "depth.txt", "1305031102.0 depth/x.png\nnot-a-time depth/y.png\n");
  EXPECT_DATA_ERROR(listRecording({tum.dir}), ErrorKind::kInvalidValue, "depth.txt");
  test::writeText(tum.dir / "depth.txt", "1305031102.0\n");
  EXPECT_DATA_ERROR(listRecording({tum.dir}), ErrorKind::kInvalidValue, "line 1");
  fs::remove(tum.dir / "depth.txt");
  EXPECT_DATA_ERROR(listRecording({tum.dir}), ErrorKind::kMissingFile, "depth.txt");

  // Not a recording at all.
  fs::create_directories(dir / "empty");
  EXPECT_DATA_ERROR(listRecording({dir / "empty"}), ErrorKind::kMissingFile, "empty");
  EXPECT_DATA_ERROR(listRecording({dir / "nowhere"}), ErrorKind::kMissingFile, "nowhere");
  expectNothingWritten(dir.path());
}

TEST(RecordingImport, AFolderThatIsNotADatasetIsNotWrittenInto) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  test::writeText(dir / "bop" / "notes.txt", "mine");
  EXPECT_DATA_ERROR(importRecording(listRecording({tum.dir}), optionsFor(dir / "bop", tum.dir / "camera_info.yaml")),
                    ErrorKind::kMissingFile, "models_info.json");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "bop"), fs::directory_iterator()), 1);
}

TEST(RecordingImport, CancellingLeavesNothingBehind) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  CancelFlag cancel;
  cancel.cancel();
  EXPECT_THROW(importRecording(listRecording({tum.dir}), optionsFor(dir / "bop", tum.dir / "camera_info.yaml"), &cancel), Cancelled);
  expectNothingWritten(dir.path());
}

int run(const std::string& arguments, const fs::path& log, std::string* text) { return test::runLchf(arguments, log, text); }

TEST(ImportAndTrackCommands, ARecordingImportedAndTrackedFromTheCommandLineGetsEveryCamera) {
  const Source& s = generated();
  test::TempDir dir;
  const TumRecording tum = writeTum(dir / "tum", s);
  std::string out;
  ASSERT_EQ(run("import --out " + (dir / "bop").string() + " --intrinsics " + (tum.dir / "camera_info.yaml").string() +
                    " --depth-scale 0.2 " + tum.dir.string(),
                dir / "import.log", &out),
            0)
      << out;
  EXPECT_NE(out.find("8 frame(s) 640x480"), std::string::npos) << out;
  EXPECT_NE(out.find("left out 2 image(s)"), std::string::npos) << out;
  ASSERT_EQ(run("track --dataset " + (dir / "bop").string() + " --scene 0", dir / "track.log", &out), 0) << out;
  EXPECT_NE(out.find("8 of 8 frame(s) tracked, reference 4"), std::string::npos) << out;
  const annotation::AnnotationProject project =
      annotation::loadProject(annotation::defaultProjectFile(dir / "bop" / "test" / "000000"));
  ASSERT_EQ(project.cameras.size(), 8u);
  for (const auto& [im_id, camera] : project.cameras) {
    EXPECT_EQ(camera.provenance, im_id == 4 ? annotation::Provenance::kReference : annotation::Provenance::kTracked);
    const Rigid3d truth = s.true_cam_from_world[4] * s.true_cam_from_world[im_id].inverse();
    const Rigid3d diff = truth.inverse() * camera.world_from_cam;
    EXPECT_LT(diff.translation.norm(), 2.0) << "frame " << im_id;
    EXPECT_LT(Eigen::AngleAxisd(diff.rotation).angle() * 180.0 / M_PI, 0.3) << "frame " << im_id;
  }
  // A bad source is an error naming it, exit status 2.
  EXPECT_EQ(run("import --out " + (dir / "more").string() + " --fx 500 --fy 500 --cx 320 --cy 240 " + (dir / "nowhere").string(),
                dir / "bad.log", &out),
            2);
  EXPECT_NE(out.find("nowhere"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "more"));
}

}  // namespace
}  // namespace lchf::recording
