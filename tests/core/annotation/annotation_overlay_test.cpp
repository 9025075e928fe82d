#include "annotation/annotation_overlay.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "render/rasterizer.h"
#include "test_support.h"

namespace lchf::annotation {
namespace {

const Intrinsics kK{575.0, 575.0, 319.5, 239.5, 640, 480};

// A box 600 mm away; a measured wall at 500 mm covers the left half of the image, so the
// box's left part is hidden and its right part visible.
TEST(AnnotationOverlay, HiddenPartsAreHatchedAndVisiblePartsFilled) {
  const ObjectModel box = test::makeBox(200, 100, 50);
  const Rigid3d cam_from_model{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 600)};
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(0));
  depth.colRange(0, 320).setTo(500.0f);  // wall in front of the left half
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  OverlayMasks masks;
  const cv::Mat out = drawAnnotationOverlay(grey, depth, kK, {{&box, cam_from_model, {0, 0, 255}, false, ""}}, {}, {},
                                            &masks);
  ASSERT_EQ(masks.visible.size(), 1u);
  const cv::Mat full = renderMask(kK, {&box, cam_from_model});
  const int all = cv::countNonZero(full);
  const int visible = cv::countNonZero(masks.visible[0]);
  const int hidden = cv::countNonZero(masks.hidden[0]);
  EXPECT_GT(visible, all / 3);
  EXPECT_GT(hidden, all / 3);
  EXPECT_EQ(visible + hidden, all);
  // Every hidden pixel is left of the wall's edge, every visible one right of it.
  cv::Mat left_visible = masks.visible[0].colRange(0, 320);
  EXPECT_EQ(cv::countNonZero(left_visible), 0);
  EXPECT_EQ(cv::countNonZero(masks.hidden[0].colRange(320, 640)), 0);
  // Inside the visible part (away from the outline) the colour is the blend; inside the hidden
  // part pixels are either untouched or hatched at full colour, never blended.
  const cv::Vec3b blended = out.at<cv::Vec3b>(240, 400);
  EXPECT_NEAR(blended[2], 0.4 * 255 + 0.6 * 90, 2);
  EXPECT_NEAR(blended[0], 0.6 * 90, 2);
  int hatched = 0, untouched = 0;
  for (int u = 240; u < 300; ++u) {
    const cv::Vec3b p = out.at<cv::Vec3b>(240, u);
    if (p == cv::Vec3b(0, 0, 255)) ++hatched;
    else if (p == cv::Vec3b(90, 90, 90)) ++untouched;
  }
  EXPECT_EQ(hatched + untouched, 60);
  EXPECT_GE(hatched, 8);
  EXPECT_GE(untouched, 40);
}

// A proposal is a dashed outline: nothing inside it is touched, and its outline has gaps.
TEST(AnnotationOverlay, AProposalIsADashedOutlineWithNothingFilledOrHatched) {
  const ObjectModel box = test::makeBox(200, 100, 50);
  const Rigid3d cam_from_model{Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 600)};
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(0));
  depth.colRange(0, 320).setTo(500.0f);
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  OverlayInstance proposal{&box, cam_from_model, {0, 0, 255}, false, ""};
  proposal.proposal = true;
  OverlayMasks masks;
  const cv::Mat out = drawAnnotationOverlay(grey, depth, kK, {proposal}, {}, {}, &masks);
  const cv::Mat full = renderMask(kK, {&box, cam_from_model});
  cv::Mat inner;
  cv::erode(full, inner, cv::Mat(), {-1, -1}, 4);
  cv::Mat changed;
  cv::inRange(out, cv::Scalar(90, 90, 90), cv::Scalar(90, 90, 90), changed);
  changed = ~changed;
  EXPECT_EQ(cv::countNonZero(changed & inner), 0) << "inside is left as it was, hidden part included";
  cv::Mat ring;
  cv::dilate(full, ring, cv::Mat(), {-1, -1}, 1);
  cv::Mat edge = ring & ~inner;
  const int drawn = cv::countNonZero(changed & edge);
  EXPECT_GT(drawn, 200);
  // Along the bottom edge (the box spans about 192 px) the dashes leave gaps.
  int gaps = 0;
  const cv::Rect box_rect = cv::boundingRect(full);
  const int v = box_rect.y + box_rect.height - 1;
  for (int u = box_rect.x + 10; u < box_rect.x + box_rect.width - 10; ++u) gaps += out.at<cv::Vec3b>(v, u) == cv::Vec3b(90, 90, 90);
  EXPECT_GT(gaps, 30);
}

TEST(AnnotationOverlay, WithoutDepthEverythingIsVisibleAndKeypointsAreDrawn) {
  const ObjectModel box = test::makeBox(100, 100, 100);
  const cv::Mat black(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  OverlayMasks masks;
  OverlayKeypoint kp;
  kp.keypoint_id = 7;
  kp.pixel = {100.25, 80.75};
  kp.predicted = Eigen::Vector2d(110.0, 90.0);
  const cv::Mat out = drawAnnotationOverlay(
      black, cv::Mat(), kK, {{&box, {Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 800)}, {255, 0, 0}, true, "#1"}},
      {kp}, {}, &masks);
  EXPECT_EQ(cv::countNonZero(masks.hidden[0]), 0);
  EXPECT_GT(cv::countNonZero(masks.visible[0]), 1000);
  // The keypoint's ring passes 5 px from its centre.
  EXPECT_GT(cv::norm(out.at<cv::Vec3b>(81, 105)), 50.0);
  // An instance without a model is skipped, not a crash.
  const cv::Mat same = drawAnnotationOverlay(black, cv::Mat(), kK, {{nullptr, {}, {}, false, ""}}, {}, {}, &masks);
  EXPECT_EQ(cv::countNonZero(masks.visible[0]), 0);
  EXPECT_EQ(cv::norm(same), 0.0);
}

TEST(AnnotationOverlay, DepthDifferenceColoursAreSignedAndSaturate) {
  cv::Mat d(1, 4, CV_32F);
  d.at<float>(0) = 0.0f;
  d.at<float>(1) = 40.0f;
  d.at<float>(2) = -10.0f;
  d.at<float>(3) = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat c = colouriseDepthDifference(d, 20.0);
  EXPECT_EQ(c.at<cv::Vec3b>(0), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(c.at<cv::Vec3b>(1), cv::Vec3b(0, 0, 255));   // behind: red
  EXPECT_EQ(c.at<cv::Vec3b>(2), cv::Vec3b(255, 128, 128));  // in front: halfway to blue
  EXPECT_EQ(c.at<cv::Vec3b>(3), cv::Vec3b(0, 0, 0));
  const cv::Mat bar = depthDifferenceColourBar(101, 4);
  EXPECT_EQ(bar.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(bar.at<cv::Vec3b>(100, 0), cv::Vec3b(255, 0, 0));
}

}  // namespace
}  // namespace lchf::annotation
