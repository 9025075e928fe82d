// `lchf propose`: the detector run on a scene's registered frames, its detections clustered
// into proposed instances (proposals/instance_proposals.h), written into the scene's annotation
// project as pending proposals for the studio's Instances tab; --accept-all makes them
// instances at once (provenance "proposed"), for scripted annotation.
#include <cstdio>
#include <memory>

#include "annotation/project.h"
#include "commands.h"
#include "detector_flags.h"
#include "lchf/detect_frame.h"
#include "lchf/forest_io.h"
#include "progress_bar.h"
#include "proposals/instance_proposals.h"

namespace lchf::cli {
namespace {

struct ProposeCommandOptions {
  std::string dataset, project;
  int scene = 0;
  std::vector<std::string> forests;
  proposals::ProposalOptions proposals;
  detector::DetectorOptions detector;
  bool accept_all = false;
};

int runPropose(const ProposeCommandOptions& o) {
  if (std::string e = o.detector.validate(); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return 2;
  }
  if (std::string e = o.proposals.validate(); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return 2;
  }
  const auto dataset = Dataset::open(o.dataset);
  const auto scene = dataset->scene(o.scene);
  const std::filesystem::path project_file =
      o.project.empty() ? annotation::defaultProjectFile(scene->layout.dir) : std::filesystem::path(o.project);
  std::error_code ec;
  if (!std::filesystem::exists(project_file, ec)) {
    std::fprintf(stderr, "error: %s: no annotation project; register the cameras first (lchf track --dataset %s --scene %d)\n",
                 project_file.c_str(), o.dataset.c_str(), o.scene);
    return 2;
  }
  annotation::AnnotationProject project = annotation::loadProject(project_file);
  if (project.scene_id != o.scene) {
    std::fprintf(stderr, "error: %s is the project of scene %d, not %d\n", project_file.c_str(), project.scene_id, o.scene);
    return 2;
  }
  const std::vector<std::shared_ptr<const detector::Forest>> forests = detector::loadForests(o.forests);
  const detector::ModelLookup models = [&](int obj_id) {
    return dataset->modelsInfo().count(obj_id) ? dataset->model(obj_id) : nullptr;
  };
  ProgressBar progress;
  proposals::ProposalRun run;
  try {
    const std::vector<detector::DetectorModel> objects = detector::prepareDetectorModels(forests, models, o.detector);
    run = proposals::proposeInstances(*dataset, project, objects, o.detector, o.proposals, &progress);
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled: the project is as it was\n");
    return 130;
  }
  for (const proposals::ProposalFrame& f : run.frames) {
    if (!f.failure.empty()) std::printf("image %d skipped: %s\n", f.im_id, f.failure.c_str());
  }
  std::printf("%d valid detection(s) in %zu frame(s) (%.1f s), %d cluster(s): %zu proposal(s); left out: %d too little "
              "support, %d poor fit, %d overlapping a better one, %d already annotated\n",
              run.detections, run.frames.size(), run.detect_seconds, run.clusters, run.proposals.size(),
              run.too_little_support, run.poor_fit, run.duplicates, run.already_annotated);
  std::printf("%-4s %-6s %-9s %-6s %-7s %s\n", "#", "obj_id", "support", "fit", "score", "centre (world, mm)");
  const std::string now = annotation::timestampNow();
  for (annotation::InstanceProposal& p : run.proposals) p.timestamp = now;
  proposals::setProposals(&project, run.proposals);
  for (const auto& [id, p] : project.proposals) {
    const Eigen::Vector3d t = p.world_from_model.translation;
    std::printf("%-4d %-6d %2zu of %-3d %-6.3f %-7.4f %.1f %.1f %.1f\n", id, p.obj_id, p.support.size(), p.frames_in_view,
                p.fit, p.score, t.x(), t.y(), t.z());
  }
  const int accepted = o.accept_all ? proposals::acceptAllProposals(&project, now) : 0;
  annotation::saveProject(project_file, project);
  if (o.accept_all) {
    std::printf("accepted %d proposal(s) as instances; wrote %s\n", accepted, project_file.c_str());
  } else {
    std::printf("wrote %s: accept or reject the proposals in the studio (Annotate tab, Instances), or run again with "
                "--accept-all\n", project_file.c_str());
  }
  return 0;
}

}  // namespace

std::function<int()> addProposeCommand(CLI::App& app) {
  auto o = std::make_shared<ProposeCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "propose", "Propose a scene's object instances by detecting them in its registered frames, into its annotation project");
  cmd->add_option("--dataset", o->dataset, "BOP dataset")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--scene", o->scene, "scene id")->capture_default_str();
  cmd->add_option("--forest", o->forests, "forest file(s), one per object")->required()->check(CLI::ExistingFile);
  cmd->add_option("--project", o->project, "annotation project file (default: lchf_annotation.json in the scene folder)");
  cmd->add_option("--max-frames", o->proposals.max_frames,
                  "registered frames to detect in, spread evenly over the sequence (0: all)")->capture_default_str();
  cmd->add_option("--min-support", o->proposals.min_support, "frames that must agree on a proposal")->capture_default_str();
  cmd->add_option("--min-support-fraction", o->proposals.min_support_fraction,
                  "share of the frames that see a proposal that must agree on it")->capture_default_str();
  cmd->add_option("--min-fit", o->proposals.min_fit,
                  "share of a proposal's pixels the measured depth must confirm")->capture_default_str();
  cmd->add_flag("--accept-all", o->accept_all, "accept every proposal as an instance (provenance \"proposed\")");
  addDetectorFlags(cmd, &o->detector);
  return [cmd, o]() { return cmd->parsed() ? runPropose(*o) : -1; };
}

}  // namespace lchf::cli
