#include "proposals/instance_proposals.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "lchf/detect_frame.h"
#include "proposals/symmetric_pose.h"
#include "render/rasterizer.h"

namespace lchf::proposals {
namespace {

using annotation::AnnotationProject;
using annotation::InstanceProposal;
using annotation::RegisteredDepth;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Two instances overlap when their bounding-box centres are closer than half their mean
// diameter: two solid objects cannot (their surfaces would interpenetrate unless both are
// very thin), while one instance's detections from different frames always are.
bool overlap(int obj_a, const Rigid3d& a, int obj_b, const Rigid3d& b, const ModelsInfo& infos) {
  const ModelInfo& ia = infos.at(obj_a);
  const ModelInfo& ib = infos.at(obj_b);
  return (centreOf(a, ia) - centreOf(b, ib)).norm() < 0.25 * (ia.diameter + ib.diameter);
}

bool inView(const Rigid3d& cam_from_model, const ModelInfo& info, const Intrinsics& k) {
  const Eigen::Vector3d c = centreOf(cam_from_model, info);
  if (c.z() <= 0.0) return false;
  const Eigen::Vector2d uv = k.project(c);
  return uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < k.width && uv.y() < k.height;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string ProposalOptions::validate() const {
  if (max_frames < 0) return "max_frames must not be negative (0: all frames)";
  if (!(cluster.translation_fraction > 0.0 && cluster.translation_fraction <= 1.0)) {
    return "cluster.translation_fraction must be in (0, 1]";
  }
  if (!(cluster.rotation_deg > 0.0 && cluster.rotation_deg <= 180.0)) return "cluster.rotation_deg must be in (0, 180]";
  if (min_support < 1) return "min_support must be at least 1";
  if (!(min_support_fraction >= 0.0 && min_support_fraction <= 1.0)) return "min_support_fraction must be in [0, 1]";
  if (!(min_fit >= 0.0 && min_fit <= 1.0)) return "min_fit must be in [0, 1]";
  if (!(fit_tolerance_mm > 0.0 && fit_tolerance_mm <= 200.0)) return "fit_tolerance_mm must be in (0, 200]";
  return "";
}

std::vector<int> proposalFrames(const AnnotationProject& project, int max_frames) {
  std::vector<int> registered;
  for (const auto& [im_id, camera] : project.cameras) registered.push_back(im_id);
  const int n = static_cast<int>(registered.size());
  if (max_frames <= 0 || n <= max_frames) return registered;
  std::vector<int> chosen;
  for (int i = 0; i < max_frames; ++i) {
    // Evenly from the first to the last: both ends of the sweep see the most different sides.
    const int index = max_frames == 1 ? n / 2 : static_cast<int>(std::lround(i * (n - 1.0) / (max_frames - 1.0)));
    if (chosen.empty() || chosen.back() != registered[index]) chosen.push_back(registered[index]);
  }
  return chosen;
}

double depthFit(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                const Intrinsics& intrinsics, double tolerance_mm) {
  if (depth_mm.empty() || depth_mm.type() != CV_32FC1) return -1.0;
  Intrinsics sized = intrinsics;
  sized.width = depth_mm.cols;
  sized.height = depth_mm.rows;
  const RenderResult r = render(sized, {{&model, cam_from_model}});
  long agree = 0, contradict = 0;
  for (int y = r.drawn.y; y < r.drawn.y + r.drawn.height; ++y) {
    for (int x = r.drawn.x; x < r.drawn.x + r.drawn.width; ++x) {
      const float z = r.depth_mm.at<float>(y, x), m = depth_mm.at<float>(y, x);
      if (!(z > 0.0f) || !(m > 0.0f) || !std::isfinite(m)) continue;
      if (std::abs(m - z) <= tolerance_mm) {
        ++agree;
      } else if (m > z) {
        ++contradict;  // the sensor saw past where the model's surface would be
      }
    }
  }
  return agree + contradict < 50 ? -1.0 : static_cast<double>(agree) / static_cast<double>(agree + contradict);
}

ProposalRun proposalsFromDetections(const std::vector<WorldDetection>& detections, const std::vector<RegisteredDepth>& views,
                                    const Dataset& dataset, const AnnotationProject& project, const ProposalOptions& options) {
  const auto started = Clock::now();
  const ModelsInfo& infos = dataset.modelsInfo();
  ProposalRun run;
  run.detections = static_cast<int>(detections.size());
  const std::vector<DetectionCluster> clusters = clusterDetections(detections, infos, options.cluster);
  run.clusters = static_cast<int>(clusters.size());

  std::vector<InstanceProposal> candidates;
  for (const DetectionCluster& c : clusters) {
    const ModelInfo& info = infos.at(c.obj_id);
    const auto model = dataset.model(c.obj_id);
    InstanceProposal p;
    p.obj_id = c.obj_id;
    p.world_from_model = c.world_from_model;
    for (int m : c.members) p.support.push_back(detections[m].im_id);
    std::sort(p.support.begin(), p.support.end());
    p.score = c.score_sum / static_cast<double>(c.members.size());
    std::vector<double> fits;
    for (const RegisteredDepth& v : views) {
      const Rigid3d cam_from_model = v.world_from_cam.inverse() * c.world_from_model;
      if (!inView(cam_from_model, info, v.intrinsics)) continue;
      ++p.frames_in_view;
      const double fit = depthFit(*model, cam_from_model, v.depth_mm, v.intrinsics, options.fit_tolerance_mm);
      if (fit >= 0.0) fits.push_back(fit);
    }
    // A frame that sees it is one whose detections it needs: the frames of its support do.
    p.frames_in_view = std::max(p.frames_in_view, static_cast<int>(p.support.size()));
    p.fit = std::max(0.0, median(fits));
    const int support = static_cast<int>(p.support.size());
    if (support < options.min_support || support < options.min_support_fraction * p.frames_in_view) {
      ++run.too_little_support;
    } else if (p.fit < options.min_fit) {
      ++run.poor_fit;
    } else {
      candidates.push_back(std::move(p));
    }
  }
  // Most supported first (then best fit): where two overlap, the better one stays.
  std::stable_sort(candidates.begin(), candidates.end(), [](const InstanceProposal& a, const InstanceProposal& b) {
    if (a.support.size() != b.support.size()) return a.support.size() > b.support.size();
    return a.fit > b.fit;
  });
  for (InstanceProposal& p : candidates) {
    const bool annotated = std::any_of(project.instances.begin(), project.instances.end(), [&](const auto& entry) {
      return infos.contains(entry.second.obj_id) &&
             overlap(p.obj_id, p.world_from_model, entry.second.obj_id, entry.second.world_from_model, infos);
    });
    const bool duplicate = std::any_of(run.proposals.begin(), run.proposals.end(), [&](const InstanceProposal& q) {
      return overlap(p.obj_id, p.world_from_model, q.obj_id, q.world_from_model, infos);
    });
    if (annotated) {
      ++run.already_annotated;
    } else if (duplicate) {
      ++run.duplicates;
    } else {
      run.proposals.push_back(std::move(p));
    }
  }
  run.cluster_seconds = secondsSince(started);
  return run;
}

ProposalRun proposeInstances(const Dataset& dataset, const AnnotationProject& project,
                             const std::vector<detector::DetectorModel>& objects, const detector::DetectorOptions& detector,
                             const ProposalOptions& options, ProgressSink* progress) {
  if (const std::string problem = options.validate(); !problem.empty()) {
    throw std::invalid_argument("proposal options: " + problem);
  }
  if (objects.empty()) throw std::invalid_argument("no forest to propose instances with");
  std::string unknown;
  for (const detector::DetectorModel& o : objects) {
    if (o.forest && !dataset.modelsInfo().contains(o.forest->obj_id)) unknown += " " + std::to_string(o.forest->obj_id);
  }
  if (!unknown.empty()) {
    // Proposals are placed, judged and exported with the meshes of the dataset's models/.
    throw std::invalid_argument("the dataset has no model of object(s)" + unknown + " (" + dataset.modelsDir().string() +
                                "): add the mesh the forest was trained from");
  }
  const std::vector<int> frames = proposalFrames(project, options.max_frames);
  if (frames.empty()) throw std::invalid_argument("no registered frame: register or track the cameras first");

  std::vector<WorldDetection> detections;
  std::vector<RegisteredDepth> views;
  std::vector<ProposalFrame> report;
  double detect_seconds = 0.0;
  const long total = static_cast<long>(frames.size());
  for (long i = 0; i < total; ++i) {
    reportProgress(progress, "proposing instances: detecting", i, total);
    ProposalFrame entry;
    entry.im_id = frames[i];
    try {
      const Frame frame = dataset.loadFrame(project.scene_id, frames[i]);
      if (!frame.hasDepth()) throw std::invalid_argument("no depth image");
      CancellationOf cancellation(progress);
      const auto started = Clock::now();
      const detector::FrameDetection found = detector::detectInFrame(objects, frame, detector, &cancellation);
      entry.seconds = secondsSince(started);
      const Rigid3d& world_from_cam = project.cameras.at(frames[i]).world_from_cam;
      for (const detector::ObjectDetection& o : found.objects) {
        for (const detector::Hypothesis& h : o.result.hypotheses) {
          if (!h.valid || !dataset.modelsInfo().contains(o.obj_id)) continue;
          detections.push_back({frames[i], o.obj_id, world_from_cam * h.cam_from_model, h.score});
          ++entry.detections;
        }
      }
      views.push_back({frames[i], frame.depth_mm, frame.camera.intrinsics, world_from_cam});
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      // One unreadable frame costs its votes, not the run (the report names it).
      entry.failure = e.what();
    }
    detect_seconds += entry.seconds;
    report.push_back(std::move(entry));
  }
  reportProgress(progress, "proposing instances: clustering", total, total);
  ProposalRun run = proposalsFromDetections(detections, views, dataset, project, options);
  run.frames = std::move(report);
  run.detect_seconds = detect_seconds;
  return run;
}

void setProposals(AnnotationProject* project, const std::vector<InstanceProposal>& proposals) {
  project->proposals.clear();
  for (const InstanceProposal& p : proposals) project->proposals[project->nextProposalId()] = p;
}

int acceptProposal(AnnotationProject* project, int proposal_id, const std::string& timestamp) {
  const auto it = project->proposals.find(proposal_id);
  if (it == project->proposals.end()) return 0;
  const int instance_id = project->nextInstanceId();
  project->instances[instance_id] = {it->second.obj_id, it->second.world_from_model, annotation::Provenance::kProposed, timestamp};
  project->proposals.erase(it);
  return instance_id;
}

int acceptAllProposals(AnnotationProject* project, const std::string& timestamp) {
  int accepted = 0;
  while (!project->proposals.empty()) accepted += acceptProposal(project, project->proposals.begin()->first, timestamp) > 0;
  return accepted;
}

bool rejectProposal(AnnotationProject* project, int proposal_id) { return project->proposals.erase(proposal_id) > 0; }

}  // namespace lchf::proposals
