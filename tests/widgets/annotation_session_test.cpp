// The annotation session: every kind of edit undone and redone gives back the exact state;
// the work survives a killed process through the autosave.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QProcess>
#include <QThread>
#include <cstdlib>

#include "annotation_session.h"
#include "test_support.h"

namespace lchf::widgets {
namespace {

annotation::AnnotationProject freshProject() {
  annotation::AnnotationProject p;
  p.dataset_root = "/data/scene";
  p.scene_id = 3;
  p.reference_im_id = 0;
  return p;
}

annotation::KeypointObservation observation(double u, double v, double z) {
  annotation::KeypointObservation o;
  o.pixel = {u, v};
  o.lifted = annotation::LiftedPoint{Eigen::Vector3d(u - 320, v - 240, z), Eigen::Vector2d(0.1, -0.2), 0.3};
  return o;
}

Rigid3d pose(double angle, double x) {
  return Rigid3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(x, 20, 700));
}

// Makes one edit of every kind.
void editEveryKind(AnnotationSession& s) {
  const int k = s.addKeypointObservation(0, 0, observation(100.25, 80.5, 800));
  s.addKeypointObservation(k, 1, observation(110.75, 82.0, 810));
  s.addKeypointObservation(0, 1, observation(300, 200, 790));
  s.removeKeypointObservation(k, 0);
  std::map<int, annotation::CameraRegistration> cams;
  cams[0] = {Rigid3d(), annotation::Provenance::kReference, "2026-12-15T00:00:00Z"};
  cams[1] = {pose(0.1, 5), annotation::Provenance::kKeypoints, "2026-12-15T00:00:01Z"};
  s.setCameraRegistrations(cams, "Register");
  const int i = s.addInstance({2, pose(0.3, 10), annotation::Provenance::kPointPairs, "2026-12-15T00:00:02Z"});
  s.addInstance({1, pose(-0.4, -30), annotation::Provenance::kPnp, "2026-12-15T00:00:03Z"});
  s.setInstancePose(i, pose(0.31, 11), annotation::Provenance::kIcp, "ICP");
  s.removeInstance(i);
  s.setNotes("cup 2 is half hidden");
}

TEST(AnnotationSession, UndoAndRedoOfEveryEditGiveTheExactStates) {
  test::TempDir dir;
  AnnotationSession s;
  s.open(dir / "scene.json", freshProject());
  std::vector<annotation::AnnotationProject> states = {s.project()};
  QObject::connect(s.undoStack(), &QUndoStack::indexChanged, [&](int) {});
  editEveryKind(s);
  const int edits = s.undoStack()->count();
  EXPECT_EQ(edits, 10);
  // Record every state by walking back, then check each step both ways.
  std::vector<annotation::AnnotationProject> forward(edits + 1);
  forward[edits] = s.project();
  for (int i = edits - 1; i >= 0; --i) {
    s.undoStack()->undo();
    forward[i] = s.project();
    EXPECT_FALSE(forward[i] == forward[i + 1]) << "edit " << i << " changed nothing";
  }
  EXPECT_TRUE(forward[0] == freshProject());
  for (int i = 1; i <= edits; ++i) {
    s.undoStack()->redo();
    EXPECT_TRUE(s.project() == forward[i]) << "redo " << i;
  }
  for (int i = edits - 1; i >= 0; --i) {
    s.undoStack()->undo();
    EXPECT_TRUE(s.project() == forward[i]) << "undo to " << i;
  }
  // A no-op edit is no command.
  s.setNotes("");
  EXPECT_EQ(s.undoStack()->index(), 0);
}

TEST(AnnotationSession, SaveAndReopenAndAutosaveAfterEveryEdit) {
  test::TempDir dir;
  AnnotationSession s;
  s.open(dir / "scene.json", freshProject());
  editEveryKind(s);
  EXPECT_EQ(s.autosaveCount(), 10);
  EXPECT_TRUE(std::filesystem::exists(s.autosaveFile()));
  EXPECT_TRUE(s.isModified());
  s.save();
  EXPECT_FALSE(s.isModified());
  EXPECT_FALSE(std::filesystem::exists(s.autosaveFile()));
  AnnotationSession again;
  again.open(dir / "scene.json", freshProject());
  EXPECT_TRUE(again.project() == s.project());
  EXPECT_FALSE(again.hasRecoverableAutosave());
}

// Run as a child process by the test below: edits, says so, and waits to be killed.
TEST(AnnotationSessionChild, EditsThenWaitsToBeKilled) {
  const char* path = std::getenv("LCHF_ANNOTATION_CHILD_PROJECT");
  if (path == nullptr) GTEST_SKIP() << "only run as the child of KilledSessionIsRecovered";
  AnnotationSession s;
  s.open(path, freshProject());
  editEveryKind(s);
  std::printf("EDITED\n");
  std::fflush(stdout);
  QThread::sleep(60);
}

TEST(AnnotationSession, KilledSessionIsRecovered) {
  test::TempDir dir;
  const auto project = dir / "scene.json";
  {  // a saved starting point, older than the work to come
    AnnotationSession s;
    s.open(project, freshProject());
    s.setNotes("saved");
    s.save();
  }
  QProcess child;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("LCHF_ANNOTATION_CHILD_PROJECT", QString::fromStdString(project.string()));
  child.setProcessEnvironment(env);
  child.start(QCoreApplication::applicationFilePath(), {"--gtest_filter=AnnotationSessionChild.*"});
  ASSERT_TRUE(child.waitForStarted(10000));
  QByteArray out;
  while (!out.contains("EDITED") && child.waitForReadyRead(30000)) out += child.readAllStandardOutput();
  ASSERT_TRUE(out.contains("EDITED")) << out.toStdString();
  child.kill();  // SIGKILL: no destructor, no save
  child.waitForFinished(10000);

  AnnotationSession reopened;
  reopened.open(project, freshProject());
  EXPECT_EQ(reopened.project().notes, "saved");
  ASSERT_TRUE(reopened.hasRecoverableAutosave());
  reopened.restoreAutosave();
  AnnotationSession reference;  // what the child did, done here
  reference.open(dir / "reference.json", freshProject());
  editEveryKind(reference);
  EXPECT_EQ(reopened.project().keypoints, reference.project().keypoints);
  EXPECT_EQ(reopened.project().instances.size(), reference.project().instances.size());
  EXPECT_EQ(reopened.project().notes, "cup 2 is half hidden");
  reopened.undoStack()->undo();  // the recovery itself is undoable
  EXPECT_EQ(reopened.project().notes, "saved");
}

}  // namespace
}  // namespace lchf::widgets
