#include "lchf/patch.h"
#include "lchf/packed_tree.h"
#include "lchf/patch_probe.h"

#include <gtest/gtest.h>

#include "render/rasterizer.h"
#include "synth/bundled_objects.h"

namespace lchf::detector {
namespace {

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

struct View {
  Modalities modalities;
  cv::Mat mask;
};

View renderView(const ObjectModel& model, const Rigid3d& pose, const ObjectModel* background = nullptr,
                const Rigid3d& background_pose = Rigid3d()) {
  RenderOptions options;
  options.want_colour = true;
  std::vector<RenderInstance> instances = {{&model, pose}};
  if (background) instances.push_back({background, background_pose});
  const RenderResult r = render(kCamera, instances, options);
  return {computeModalities(r.colour, r.depth_mm, kCamera), r.instance_id == 1};
}

cv::Point projectedCentre(const Rigid3d& pose) {
  const Eigen::Vector2d uv = kCamera.project(pose.translation);
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

// The cup seen from the side at 600 mm, with an 80 mm template at its centre.
struct CupPatch {
  Modalities modalities;
  PatchOptions options;
  PatchTemplate templ;
};

CupPatch cupPatch() {
  const ObjectModel cup = synth::bundledObject(1).model;
  const Rigid3d pose(Eigen::AngleAxisd(-1.9, Eigen::Vector3d::UnitX()).toRotationMatrix(), {0, 0, 600});
  const View view = renderView(cup, pose);
  CupPatch c;
  c.modalities = view.modalities;
  c.options.side_mm = 80.0;
  c.templ = extractTemplate(view.modalities, view.mask, kCamera, projectedCentre(pose), c.options);
  return c;
}

}  // namespace

TEST(Patch, SimilarityIsScaleInvariantAndDiscriminative) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(-1.9, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  const Rigid3d near_pose(r, {0, 0, 500}), far_pose(r, {0, 0, 1000});
  PatchOptions options;
  options.side_mm = 2.0 / 3.0 * cup.bboxSize().maxCoeff();
  const View near = renderView(cup, near_pose), far = renderView(cup, far_pose);
  const PatchTemplate t = extractTemplate(near.modalities, near.mask, kCamera, projectedCentre(near_pose), options);
  ASSERT_GE(t.features.size(), 30u);
  // The same patch seen at twice the distance: the offsets scale with 1/z and it still matches.
  const float same = patchSimilarity(t, far.modalities, kCamera, projectedCentre(far_pose), options);
  EXPECT_GT(same, 0.7f);
  // A different patch: the carton, seen at the far distance.
  const ObjectModel carton = synth::bundledObject(2).model;
  const View other = renderView(carton, far_pose);
  const float different = patchSimilarity(t, other.modalities, kCamera, projectedCentre(far_pose), options);
  EXPECT_LT(different, same - 0.25f);
  // Without scale normalisation (template offsets used as pixels at the near scale) the far
  // view would not match: check that the near template in the near view is ~1.
  EXPECT_GT(patchSimilarity(t, near.modalities, kCamera, projectedCentre(near_pose), options), 0.95f);
}

TEST(Patch, ZCheckRejectsMatchingFeaturesOnAFlatBackground) {
  // A box front face: the template's normal features all lie on one plane, and its gradient
  // features on the box outline. A big flat plate with the same outline painted on it matches
  // the labels, but not the depth profile.
  ObjectModel box;
  {
    const ObjectModel b = synth::bundledObject(6).model;  // milk carton: a box with a gable
    box = b;
  }
  // Seen from the side and above, corner-on: two faces and the gable give a deep profile.
  const Rigid3d pose(Eigen::AngleAxisd(-2.2, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                         Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                     {0, 0, 700});
  PatchOptions options;
  options.side_mm = 150.0;
  const View view = renderView(box, pose);
  const cv::Point c = projectedCentre(pose);
  const PatchTemplate t = extractTemplate(view.modalities, view.mask, kCamera, c, options);
  ASSERT_GT(t.features.size(), 20u);
  // A fake: the same labels, but on a plane facing the camera at the centre's depth (so the
  // patch scale is the same): only the depth profile differs.
  Modalities fake = view.modalities;
  fake.depth_mm = cv::Mat(480, 640, CV_32F, cv::Scalar(view.modalities.depth_mm.at<float>(c)));
  options.z_check_mm = 0.0;  // off: the fake matches as well as the real thing
  const float without_check = patchSimilarity(t, fake, kCamera, c, options);
  options.z_check_mm = 30.0;
  const float with_check = patchSimilarity(t, fake, kCamera, c, options);
  const float real = patchSimilarity(t, view.modalities, kCamera, c, options);
  EXPECT_GT(without_check, 0.95f);
  EXPECT_GT(real, 0.95f);
  EXPECT_LT(with_check, without_check - 0.3f);
  std::printf("z-check: real %.2f, flat fake without check %.2f, with check %.2f\n", real, without_check, with_check);
}

TEST(Patch, FeatureSetsSelectModalities) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const Rigid3d pose(Eigen::AngleAxisd(-1.9, Eigen::Vector3d::UnitX()).toRotationMatrix(), {0, 0, 600});
  const View view = renderView(cup, pose);
  PatchOptions options;
  options.side_mm = 80.0;
  for (FeatureSet set : {FeatureSet::kRgbOnly, FeatureSet::kDepthOnly, FeatureSet::kRgbD}) {
    options.feature_set = set;
    const PatchTemplate t = extractTemplate(view.modalities, view.mask, kCamera, projectedCentre(pose), options);
    int gradients = 0, normals = 0;
    for (const auto& f : t.features) (f.modality == Modality::kGradient ? gradients : normals)++;
    if (set == FeatureSet::kRgbOnly) {
      EXPECT_EQ(normals, 0);
    } else if (set == FeatureSet::kDepthOnly) {
      EXPECT_EQ(gradients, 0);
    } else {
      EXPECT_TRUE(gradients > 0 && normals > 0);
    }
    EXPECT_LE(static_cast<int>(t.features.size()), options.gradient_features + options.normal_features);
  }
}

}  // namespace lchf::detector

namespace lchf::detector {

TEST(Patch, FeaturesAreDistinctAndSpreadOverThePatch) {
  const CupPatch c = cupPatch();
  const PatchTemplate& t = c.templ;
  ASSERT_GE(t.features.size(), 30u);
  double min_gap = 1e9;
  for (size_t i = 0; i < t.features.size(); ++i)
    for (size_t j = i + 1; j < t.features.size(); ++j) {
      if (t.features[i].modality != t.features[j].modality) continue;
      min_gap = std::min(min_gap, std::hypot(double(t.features[i].dx_mm - t.features[j].dx_mm), double(t.features[i].dy_mm - t.features[j].dy_mm)));
    }
  EXPECT_GT(min_gap, 1.0);  // millimetres: no feature picked twice
}

}  // namespace lchf::detector

namespace lchf::detector {

TEST(Patch, EarlyExitDecidesLikeTheFullSum) {
  const CupPatch c = cupPatch();
  const Modalities& m = c.modalities;
  const PatchOptions& options = c.options;
  const PatchTemplate& t = c.templ;
  int checked = 0;
  for (int y = 150; y < 330; y += 7) {
    for (int x = 230; x < 410; x += 7) {
      const float s = patchSimilarity(t, m, kCamera, {x, y}, options);
      for (float tau : {0.1f, 0.3f, 0.5f, 0.7f, 0.9f}) {
        if (std::abs(s - tau) < 2e-4f) continue;  // within the documented margin
        EXPECT_EQ(patchSimilarityExceeds(t, m, kCamera, {x, y}, options, tau), s > tau) << x << "," << y << " " << tau;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500);
}

// A patch's whole descent (PackedTree::leafOf, one AVX2 function for every node) reaches the
// leaf the reference sums choose at each node: a two-level tree of the cup template at four
// thresholds, on every fifth pixel, on both paths, turned and not.
TEST(Patch, TheDescentReachesTheLeafTheReferenceDecisionsChoose) {
  const CupPatch c = cupPatch();
  Tree tree;
  auto split = [&](float tau, int left, int right) {
    Node n;
    n.tau = tau, n.left = left, n.right = right, n.templ = c.templ;
    tree.nodes.push_back(n);
  };
  auto leaf = [&](int index) {
    Node n;
    n.leaf = index;
    tree.nodes.push_back(n);
  };
  split(0.3f, 1, 2), split(0.1f, 3, 4), split(0.7f, 5, 6);
  leaf(0), leaf(1), leaf(2), leaf(3);
  int checked = 0;
  for (bool simd : {true, false}) {
    const PatchProbe probe(c.modalities, kCamera, c.options, simd);
    for (int eighths : {0, 3}) {
      const PackedTree packed(tree, eighths);
      const PackedTemplate turned(c.templ, eighths);
      std::vector<cv::Point> centres;
      std::vector<int> expected_leaves;
      for (int y = 0; y < c.modalities.depth_mm.rows; y += 5) {
        for (int x = 0; x < c.modalities.depth_mm.cols; x += 5) {
          const bool right = probe.exceeds(turned, {x, y}, 0.3f);
          const int expected = right ? (probe.exceeds(turned, {x, y}, 0.7f) ? 3 : 2) : (probe.exceeds(turned, {x, y}, 0.1f) ? 1 : 0);
          ASSERT_EQ(packed.leafOf(probe, {x, y}), expected) << x << "," << y << " eighths " << eighths << " simd " << simd;
          checked += expected > 0;
          centres.emplace_back(x, y), expected_leaves.push_back(expected);
        }
      }
      // The patches in step (the descent's way) reach the same leaves; the grid holds pixels
      // without depth, which leave the lockstep groups.
      std::vector<int> leaves(centres.size(), -1);
      packed.leavesOf(probe, centres.data(), centres.size(), leaves.data());
      EXPECT_EQ(leaves, expected_leaves) << "eighths " << eighths << " simd " << simd;
      // and so do only the patches with depth, all in groups.
      std::vector<cv::Point> deep;
      std::vector<int> deep_expected;
      for (size_t i = 0; i < centres.size(); ++i) {
        if (c.modalities.depth_mm.at<float>(centres[i]) > 0.0f) deep.push_back(centres[i]), deep_expected.push_back(expected_leaves[i]);
      }
      ASSERT_GT(deep.size(), 50u);
      std::vector<int> deep_leaves(deep.size(), -1);
      packed.leavesOf(probe, deep.data(), deep.size(), deep_leaves.data());
      EXPECT_EQ(deep_leaves, deep_expected) << "eighths " << eighths << " simd " << simd;
    }
  }
  EXPECT_GT(checked, 100);
}

// The packed probe the descent uses decides exactly as the reference sum, and the similarity
// training takes from it is the reference's bit for bit, on every pixel of the image (borders,
// no depth, features outside), with the z-check on and off, on its AVX2 path (where the CPU has
// it) and its scalar path.
TEST(Patch, PackedProbeDecidesLikeTheFullSum) {
  const CupPatch c = cupPatch();
  const PackedTemplate packed(c.templ);
  int checked = 0, above = 0;
  for (bool simd : {true, false}) {
    for (double z_check : {c.options.z_check_mm, 0.0}) {
      PatchOptions options = c.options;
      options.z_check_mm = z_check;
      const PatchProbe probe(c.modalities, kCamera, options, simd);
      if (simd && !probe.usesSimd()) std::printf("no AVX2 on this CPU: the scalar path twice\n");
      for (int y = 0; y < c.modalities.depth_mm.rows; y += 5) {
        for (int x = 0; x < c.modalities.depth_mm.cols; x += 5) {
          const float s = patchSimilarity(c.templ, c.modalities, kCamera, {x, y}, options);
          ASSERT_EQ(probe.similarity(packed, {x, y}), s) << x << "," << y;  // bit for bit: training uses it
          for (float tau : {0.0f, 0.2f, 0.45f, 0.7f, 0.95f}) {
            if (std::abs(s - tau) < 2e-4f) continue;
            ASSERT_EQ(probe.exceeds(packed, {x, y}, tau), s > tau)
                << x << "," << y << " tau " << tau << " z-check " << z_check << " simd " << probe.usesSimd();
            ++checked;
            above += s > tau;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 100000);
  EXPECT_GT(above, 600);  // both answers occur
  EXPECT_LT(above, checked - 600);
}

}  // namespace lchf::detector

namespace lchf::detector {

// A template turned by k x 45 degrees is the template of the view turned about the optical
// axis by as much (x towards y in the image): it matches the turned view as well as the
// original matches its own view, while the unturned template and the opposite turn do not.
TEST(Patch, TurnedTemplateMatchesTheTurnedView) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const Rigid3d pose(Eigen::AngleAxisd(-1.9, Eigen::Vector3d::UnitX()).toRotationMatrix(), {0, 0, 600});
  PatchOptions options;
  options.side_mm = 80.0;
  const View view = renderView(cup, pose);
  const PatchTemplate templ = extractTemplate(view.modalities, view.mask, kCamera, projectedCentre(pose), options);
  ASSERT_GE(templ.features.size(), 30u);
  const float own = PatchProbe(view.modalities, kCamera, options).similarity(PackedTemplate(templ), projectedCentre(pose));
  EXPECT_GT(own, 0.9f);
  EXPECT_FLOAT_EQ(own, patchSimilarity(templ, view.modalities, kCamera, projectedCentre(pose), options));
  for (int eighths : {2, 4}) {
    const Rigid3d turn(Eigen::AngleAxisd(eighths * M_PI / 4.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero());
    const Rigid3d turned_pose = turn * pose;
    const View turned = renderView(cup, turned_pose);
    const PatchProbe probe(turned.modalities, kCamera, options);
    const cv::Point centre = projectedCentre(turned_pose);
    const float matched = probe.similarity(PackedTemplate(templ, eighths), centre);
    const float unturned = probe.similarity(PackedTemplate(templ, 0), centre);
    const float opposite = probe.similarity(PackedTemplate(templ, -eighths), centre);
    std::printf("turn %d x 45 deg: turned template %.2f, unturned %.2f, turned the other way %.2f\n", eighths, matched, unturned, opposite);
    EXPECT_GT(matched, own - 0.15f);  // rasterised anew: edges fall on other pixels
    EXPECT_LT(unturned, matched - 0.2f);
    if (eighths != 4) {  // a half turn is its own opposite
      EXPECT_LT(opposite, matched - 0.2f);
    }
  }
}

}  // namespace lchf::detector
