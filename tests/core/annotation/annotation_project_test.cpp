#include "annotation/project.h"
#include "annotation/project_registration.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf::annotation {
namespace {

AnnotationProject sampleProject() {
  AnnotationProject p;
  p.dataset_root = "../data/lmo";
  p.scene_id = 2;
  p.reference_im_id = 4;
  Keypoint k;
  k.label = "cup rim";
  k.observations[4].pixel = {101.25, 200.0 / 3.0};
  k.observations[4].lifted = LiftedPoint{{1.0 / 3.0, -2.5, 812.125}, {0.1, -1.7}, 0.42};
  k.observations[9].pixel = {99.5, 70.0};  // clicked on a hole: no 3D point
  p.keypoints[1] = k;
  const Rigid3d pose(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                     Eigen::Vector3d(1e-3, 123.456789012345, -7.0 / 3.0));
  p.cameras[4] = {Rigid3d(), Provenance::kReference, "2026-12-15T01:00:00Z"};
  p.cameras[9] = {pose, Provenance::kKeypoints, "2026-12-15T01:01:00Z"};
  p.instances[1] = {5, pose, Provenance::kIcp, "2026-12-15T01:02:00Z"};
  p.instances[3] = {8, pose.inverse(), Provenance::kPnp, "2026-12-15T01:03:00Z"};
  InstanceProposal proposal;
  proposal.obj_id = 2;
  proposal.world_from_model = pose;
  proposal.support = {4, 9};
  proposal.frames_in_view = 3;
  proposal.score = 0.0625;
  proposal.fit = 0.875;
  proposal.timestamp = "2026-12-18T01:04:00Z";
  p.proposals[2] = proposal;
  p.notes = "second \"pass\"\nunicode: \u00e9";
  return p;
}

TEST(AnnotationProject, SaveThenLoadGivesTheIdenticalState) {
  test::TempDir dir;
  const AnnotationProject p = sampleProject();
  saveProject(dir / "a.json", p);
  const AnnotationProject q = loadProject(dir / "a.json");
  EXPECT_EQ(q, p);
  AnnotationProject r = q;
  r.instances[1].world_from_model.translation.x() += 1e-12;  // equality is exact
  EXPECT_NE(r, p);
  EXPECT_EQ(p.nextInstanceId(), 4);
  EXPECT_EQ(AnnotationProject().nextKeypointId(), 1);
  EXPECT_EQ(p.nextProposalId(), 3);
  r = q;
  r.proposals[2].support.push_back(11);
  EXPECT_NE(r, p);
}

TEST(AnnotationProject, AFileWrittenBeforeProposalsExistedLoadsWithNone) {
  test::TempDir dir;
  saveProject(dir / "a.json", sampleProject());
  nlohmann::json old = nlohmann::json::parse(readFile(dir / "a.json"));
  old.erase("proposals");
  test::writeText(dir / "old.json", old.dump());
  AnnotationProject expected = sampleProject();
  expected.proposals.clear();
  EXPECT_EQ(loadProject(dir / "old.json"), expected);
}

TEST(AnnotationProject, ProvenanceNamesRoundTrip) {
  for (Provenance p : {Provenance::kManual, Provenance::kPointPairs, Provenance::kPnp, Provenance::kIcp,
                       Provenance::kPropagated, Provenance::kImported, Provenance::kKeypoints, Provenance::kReference, Provenance::kTracked,
                       Provenance::kProposed}) {
    EXPECT_EQ(provenanceFromName(provenanceName(p)), p);
  }
  EXPECT_FALSE(provenanceFromName("magic").has_value());
}

TEST(AnnotationProject, BadFilesGiveADataErrorNamingFileAndProblem) {
  test::TempDir dir;
  saveProject(dir / "good.json", sampleProject());
  const std::string good = readFile(dir / "good.json");
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::writeText(dir / name, text);
    return dir / name;
  };
  EXPECT_DATA_ERROR(loadProject(dir / "missing.json"), ErrorKind::kMissingFile, "missing.json");
  test::writeText(dir / "broken.json", "{\"format\": ");
  EXPECT_DATA_ERROR(loadProject(dir / "broken.json"), ErrorKind::kMalformedJson, "broken.json");
  test::writeText(dir / "foreign.json", "{\"1\": [{\"cam_R_m2c\": [1,0,0,0,1,0,0,0,1]}]}");
  EXPECT_DATA_ERROR(loadProject(dir / "foreign.json"), ErrorKind::kInvalidValue, "not an annotation project");
  EXPECT_DATA_ERROR(loadProject(variant("newer.json", "\"version\": 1", "\"version\": 7")), ErrorKind::kInvalidValue, "newer");
  EXPECT_DATA_ERROR(loadProject(variant("type.json", "\"scene_id\": 2", "\"scene_id\": \"2\"")), ErrorKind::kWrongType, "scene_id");
  EXPECT_DATA_ERROR(loadProject(variant("prov.json", "\"pnp\"", "\"guess\"")), ErrorKind::kInvalidValue, "guess");
  EXPECT_DATA_ERROR(loadProject(variant("frame.json", "\"im_id\": 9", "\"im_id\": 4")), ErrorKind::kInvalidValue, "twice");
  EXPECT_DATA_ERROR(loadProject(variant("nofield.json", "\"obj_id\": 5,", "")), ErrorKind::kMissingField, "obj_id");
  EXPECT_DATA_ERROR(loadProject(variant("support.json", "\"support\": [\n        4,\n        9\n      ]", "\"support\": [9, 4]")),
                    ErrorKind::kInvalidValue, "proposals[0].support");
  EXPECT_DATA_ERROR(loadProject(variant("fit.json", "\"fit\": 0.875", "\"fit\": 1.5")), ErrorKind::kInvalidValue, "proposals[0].fit");
  // A scaled rotation.
  nlohmann::json scaled = nlohmann::json::parse(good);
  scaled["cameras"][0]["world_from_cam"]["R"][0] = 1.5;
  test::writeText(dir / "rot.json", scaled.dump());
  EXPECT_DATA_ERROR(loadProject(dir / "rot.json"), ErrorKind::kNotARotation, "cameras[0].world_from_cam.R");
}

TEST(AnnotationProject, SightingsAndRegistrationRoundTripThroughTheProject) {
  AnnotationProject p = sampleProject();
  const std::vector<KeypointSighting> sightings = sightingsOf(p);
  ASSERT_EQ(sightings.size(), 1u);  // the click on a hole has no 3D point
  EXPECT_EQ(sightings[0].im_id, 4);
  EXPECT_EQ(sightings[0].depth_gradient, Eigen::Vector2d(0.1, -1.7));
  // The project's world is kept: a registration relative to the reference camera is anchored
  // to the reference's existing pose.
  const Rigid3d world_from_reference(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), {5, 6, 7});
  p.cameras[4].world_from_cam = world_from_reference;
  RegistrationResult r;
  r.world_from_cam[4] = Rigid3d();
  const Rigid3d reference_from_cam(Eigen::Matrix3d::Identity(), {100, 0, 0});
  r.world_from_cam[11] = reference_from_cam;
  applyRegistration(&p, r, "now");
  EXPECT_EQ(p.cameras.at(4).provenance, Provenance::kReference);
  EXPECT_EQ(p.cameras.at(11).provenance, Provenance::kKeypoints);
  EXPECT_LT((p.cameras.at(11).world_from_cam.translation - (world_from_reference * reference_from_cam).translation).norm(), 1e-12);
  EXPECT_EQ(p.cameras.at(9).timestamp, "2026-12-15T01:01:00Z");  // not in the result: untouched
}

}  // namespace
}  // namespace lchf::annotation
