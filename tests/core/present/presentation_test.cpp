// Heat maps, hypothesis overlays, presentation frames and the sequence writer.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "present/presentation_frame.h"
#include "present/sequence_writer.h"
#include "render/heat_map.h"
#include "render/hypothesis_overlay.h"
#include "render/rasterizer.h"
#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf {
namespace {

const Intrinsics kCamera{500.0, 500.0, 159.5, 119.5, 320, 240};

TEST(HeatMap, ScalesZeroToBlackAndMaxToTheTopColour) {
  cv::Mat values(2, 2, CV_32F, cv::Scalar(0.0f));
  values.at<float>(0, 1) = 2.0f;
  values.at<float>(1, 1) = 4.0f;  // saturates
  const cv::Mat heat = colouriseHeat(values, 2.0);
  EXPECT_EQ(heat.type(), CV_8UC3);
  EXPECT_LT(cv::norm(heat.at<cv::Vec3b>(0, 0)), 10.0);           // inferno starts black
  EXPECT_EQ(heat.at<cv::Vec3b>(0, 1), heat.at<cv::Vec3b>(1, 1));  // both at the top
  EXPECT_GT(heat.at<cv::Vec3b>(0, 1)[2], 200);                    // bright yellow: red high
  EXPECT_DOUBLE_EQ(mapMaximum(values), 4.0);
  EXPECT_DOUBLE_EQ(mapMaximum(cv::Mat()), 0.0);
  const cv::Mat a(1, 1, CV_8UC3, cv::Scalar(0, 0, 0)), b(1, 1, CV_8UC3, cv::Scalar(200, 100, 50));
  EXPECT_EQ(blendOver(a, b, 0.5).at<cv::Vec3b>(0, 0), cv::Vec3b(100, 50, 25));
}

TEST(HypothesisOverlay, ValidFilledRejectedOutlinedHighlightWhite) {
  const ObjectModel box = test::makeBox(60, 60, 60);
  const cv::Mat grey(kCamera.height, kCamera.width, CV_8UC3, cv::Scalar(60, 60, 60));
  const Rigid3d pose = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 600));
  const cv::Mat mask = renderMask(kCamera, {&box, pose});
  cv::Mat inner;
  cv::erode(mask, inner, cv::Mat(), {-1, -1}, 6);
  cv::Mat outside;
  cv::dilate(mask, outside, cv::Mat(), {-1, -1}, 40);
  outside = ~outside;

  HypothesisStyle style;
  style.axes = false;
  style.labels = false;
  const cv::Mat valid = drawHypotheses(grey, kCamera, {{&box, pose, {0, 0, 255}, true, false, ""}}, style);
  const cv::Mat rejected = drawHypotheses(grey, kCamera, {{&box, pose, {0, 0, 255}, false, false, ""}}, style);
  const cv::Mat highlighted = drawHypotheses(grey, kCamera, {{&box, pose, {0, 0, 255}, true, true, ""}}, style);
  // Valid: the inside is tinted red; nothing far outside changes.
  const cv::Scalar inside_mean = cv::mean(valid, inner);
  EXPECT_GT(inside_mean[2], inside_mean[0] + 50);
  cv::Mat outside_changed;
  cv::extractChannel(valid != grey, outside_changed, 0);
  EXPECT_EQ(cv::countNonZero(outside_changed & outside), 0);
  // Rejected: the inside is untouched, only a grey outline.
  EXPECT_EQ(cv::mean(rejected, inner), cv::mean(grey, inner));
  cv::Mat rejected_changed;
  cv::extractChannel(rejected != grey, rejected_changed, 0);
  EXPECT_GT(cv::countNonZero(rejected_changed), 50);
  // Highlighted: white outline pixels appear.
  cv::Mat white;
  cv::inRange(highlighted, cv::Scalar(250, 250, 250), cv::Scalar(255, 255, 255), white);
  EXPECT_GT(cv::countNonZero(white), 100);
  cv::inRange(valid, cv::Scalar(250, 250, 250), cv::Scalar(255, 255, 255), white);
  EXPECT_EQ(cv::countNonZero(white), 0);
}

TEST(PresentationFrame, LayoutsAndOnlyValidHypotheses) {
  auto box = std::make_shared<ObjectModel>(test::makeBox(60, 60, 60));
  Frame frame;
  frame.scene_id = 1;
  frame.im_id = 7;
  frame.camera.intrinsics = kCamera;
  frame.colour = cv::Mat(kCamera.height, kCamera.width, CV_8UC3, cv::Scalar(60, 60, 60));
  detector::FrameDetection detection;
  detector::ObjectDetection object;
  object.obj_id = 3;
  detector::Hypothesis h;
  h.obj_id = 3;
  h.cam_from_model = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 600));
  h.valid = false;
  object.result.hypotheses = {h};
  detector::IterationTrace trace;
  trace.foreground_probability = cv::Mat(frame.colour.size(), CV_32F, cv::Scalar(0.0f));
  trace.foreground_probability(cv::Rect(100, 80, 50, 50)).setTo(1.0f);
  object.result.trace = {trace};
  detection.objects = {object};
  const detector::ModelLookup models = [&](int) { return box; };
  PresentationOptions options;
  options.caption = false;
  // Only invalid hypotheses: the picture is the image itself.
  cv::Mat out = composePresentationFrame(frame, detection, models, {3}, options);
  EXPECT_EQ(cv::norm(out, frame.colour, cv::NORM_INF), 0.0);
  detection.objects[0].result.hypotheses[0].valid = true;
  out = composePresentationFrame(frame, detection, models, {3}, options);
  EXPECT_GT(cv::norm(out, frame.colour, cv::NORM_INF), 0.0);
  options.layout = PresentationLayout::kSideBySide;
  out = composePresentationFrame(frame, detection, models, {3}, options);
  EXPECT_EQ(out.cols, 2 * kCamera.width);
  EXPECT_GT(out.at<cv::Vec3b>(100, kCamera.width + 120)[2], 200);  // foreground 1 is bright
  EXPECT_LT(cv::norm(out.at<cv::Vec3b>(10, kCamera.width + 10)), 10.0);
  options.layout = PresentationLayout::kForegroundOverlay;
  options.caption = true;
  out = composePresentationFrame(frame, detection, models, {3}, options);
  EXPECT_EQ(out.size(), frame.colour.size());
  EXPECT_NE(out.at<cv::Vec3b>(90, 110), frame.colour.at<cv::Vec3b>(90, 110));
  options.foreground_alpha = 2.0;
  EXPECT_THROW(composePresentationFrame(frame, detection, models, {3}, options), std::invalid_argument);
  EXPECT_EQ(parseLayout(layoutName(PresentationLayout::kSideBySide)), PresentationLayout::kSideBySide);
  EXPECT_THROW(parseLayout("mosaic"), std::invalid_argument);
}

cv::Mat numberedFrame(int i) {
  cv::Mat f(120, 160, CV_8UC3, cv::Scalar(20, 20, 20));
  cv::rectangle(f, {10 + 5 * i, 30}, {50 + 5 * i, 90}, {0, 200, 255}, cv::FILLED);
  return f;
}

TEST(SequenceWriter, VideoIsReadableBackWithEveryFrame) {
  test::TempDir dir;
  const auto path = dir / "demo.avi";
  {
    SequenceWriter writer(path, 10.0);
    for (int i = 0; i < 12; ++i) writer.write(numberedFrame(i));
    EXPECT_FALSE(std::filesystem::exists(path));  // not before finish()
    EXPECT_EQ(writer.finish(), 12);
  }
  cv::VideoCapture capture(path.string());
  ASSERT_TRUE(capture.isOpened());
  int read = 0;
  cv::Mat f;
  while (capture.read(f)) {
    EXPECT_EQ(f.size(), cv::Size(160, 120));
    // Motion-JPEG is lossy: compare with the frame written, loosely.
    EXPECT_LT(cv::norm(f, numberedFrame(read), cv::NORM_L1) / f.total(), 12.0) << "frame " << read;
    ++read;
  }
  EXPECT_EQ(read, 12);
}

TEST(SequenceWriter, ImageSequenceAndNothingLeftWhenAbandoned) {
  test::TempDir dir;
  {
    SequenceWriter writer(dir / "frames", 5.0);
    for (int i = 0; i < 3; ++i) writer.write(numberedFrame(i));
    writer.finish();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "000002.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "000003.png"));
  {
    SequenceWriter abandoned(dir / "cancelled.avi", 5.0);
    abandoned.write(numberedFrame(0));
    EXPECT_DATA_ERROR(abandoned.write(cv::Mat(10, 10, CV_8UC3)), ErrorKind::kBadImage, "cancelled.avi");
    EXPECT_DATA_ERROR(abandoned.write(cv::Mat(120, 160, CV_8UC1)), ErrorKind::kBadImage, "cancelled.avi");
  }
  size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) entries += e.path().filename() != "frames";
  EXPECT_EQ(entries, 0u);  // the abandoned video's temporary is gone
  EXPECT_THROW(SequenceWriter(dir / "x.avi", 0.0), std::invalid_argument);
}

TEST(SequenceWriter, ReplacesAnOlderExportOnlyWhenTheNewOneIsComplete) {
  test::TempDir dir;
  test::writeText(dir / "demo.avi", "an older video");
  {
    SequenceWriter empty(dir / "demo.avi", 5.0);
    EXPECT_DATA_ERROR(empty.finish(), ErrorKind::kWriteFailed, "demo.avi");  // nothing to write
  }
  EXPECT_EQ(readFile(dir / "demo.avi"), "an older video");
  {
    SequenceWriter writer(dir / "demo.avi", 5.0);
    writer.write(numberedFrame(0));
    writer.finish();
  }
  EXPECT_NE(readFile(dir / "demo.avi"), "an older video");
  {  // an image-sequence folder replaced by a new one
    SequenceWriter first(dir / "frames", 5.0);
    for (int i = 0; i < 3; ++i) first.write(numberedFrame(i));
    first.finish();
    SequenceWriter second(dir / "frames", 5.0);
    second.write(numberedFrame(0));
    second.finish();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "frames" / "000000.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frames" / "000001.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frames.old"));
  test::writeText(dir / "mine" / "thesis.tex", "precious");
  EXPECT_DATA_ERROR(SequenceWriter(dir / "mine", 5.0), ErrorKind::kWriteFailed, "mine");
  EXPECT_EQ(readFile(dir / "mine" / "thesis.tex"), "precious");
}

}  // namespace
}  // namespace lchf
