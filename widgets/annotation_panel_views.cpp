// The annotation panel's pictures: the colour image with the instances and keypoints, the 3D
// view (the frame's or the fused cloud, the meshes, the gizmo) and the selected instance's
// depth-difference map with its fit.
#include <QLabel>
#include <QCheckBox>
#include <algorithm>
#include <cmath>

#include "annotation/annotation_overlay.h"
#include "annotation_panel.h"
#include "annotation_session.h"
#include "frame_view_3d.h"
#include "geometry/depth_cloud.h"
#include "image_view.h"
#include "instance_gizmo.h"
#include "magnifier.h"
#include "instance_tool.h"
#include "keypoint_tool.h"
#include "proposal_tool.h"

namespace lchf::widgets {
namespace {

const cv::Vec3b kProposalColour(255, 80, 255);  // BGR magenta; the dashes, not the colour, set proposals apart

}  // namespace

void AnnotationPanel::refreshViews() {
  if (!isVisible()) {
    views_dirty_ = true;
    return;
  }
  views_dirty_ = false;
  refreshImage();
  refresh3d();
  refreshDifferenceMap();
  emit refreshed();
}

void AnnotationPanel::refreshImage() {
  if (!dataset_ || im_id_ < 0) return;
  const Frame* f = frame(im_id_);
  if (f == nullptr) return;
  const auto& project = session_->project();
  const auto world_from_cam = worldFromCam(im_id_);
  std::vector<std::shared_ptr<const ObjectModel>> keep;  // models stay alive while drawing
  std::vector<annotation::OverlayInstance> instances;
  if (world_from_cam) {
    for (const auto& [id, instance] : project.instances) {
      auto m = model(instance.obj_id);
      if (!m) continue;
      keep.push_back(m);
      Rigid3d cam_from_model = annotation::camFromModel(*world_from_cam, instance.world_from_model);
      if (id == instances_->selected() && dragging_cam_from_model_) cam_from_model = *dragging_cam_from_model_;
      instances.push_back({m.get(), cam_from_model, instanceColour(id), id == instances_->selected(),
                           QString("#%1 obj %2").arg(id).arg(instance.obj_id).toStdString()});
    }
    // Pending proposals: dashed outlines in one colour of their own, until accepted.
    for (const auto& [id, proposal] : project.proposals) {
      auto m = model(proposal.obj_id);
      if (!m) continue;
      keep.push_back(m);
      annotation::OverlayInstance drawn{m.get(), annotation::camFromModel(*world_from_cam, proposal.world_from_model),
                                        kProposalColour, id == proposals_->selected(),
                                        QString("P%1 obj %2?").arg(id).arg(proposal.obj_id).toStdString()};
      drawn.proposal = true;
      instances.push_back(drawn);
    }
  }
  std::vector<annotation::OverlayKeypoint> keypoints;
  if (tool_ == Tool::kPointPairs || tool_ == Tool::kImagePoints) {
    // The pending picks of the placement tools.
    for (size_t i = 0; i < instances_->imagePicks().size(); ++i) keypoints.push_back({static_cast<int>(i + 1), instances_->imagePicks()[i], true, false, {}});
    if (world_from_cam) {
      for (size_t i = 0; i < instances_->scenePicks().size(); ++i) {
        const Eigen::Vector3d p = world_from_cam->inverse() * instances_->scenePicks()[i];
        if (p.z() > 1.0) keypoints.push_back({static_cast<int>(i + 1), f->camera.intrinsics.project(p), true, false, {}});
      }
    }
  } else {
    const annotation::RegistrationResult& preview = keypoints_->preview();
    std::map<std::pair<int, int>, bool> inlier;
    for (const auto& s : preview.sightings) inlier[{s.keypoint_id, s.im_id}] = s.inlier;
    const auto preview_camera = preview.world_from_cam.find(im_id_);
    for (const auto& [id, keypoint] : project.keypoints) {
      const auto it = keypoint.observations.find(im_id_);
      if (it == keypoint.observations.end()) continue;
      annotation::OverlayKeypoint k;
      k.keypoint_id = id;
      k.pixel = it->second.pixel;
      k.active = id == keypoints_->active();
      const auto used = inlier.find({id, im_id_});
      k.outlier = used != inlier.end() && !used->second;
      const auto report = preview.keypoints.find(id);
      if (preview_camera != preview.world_from_cam.end() && report != preview.keypoints.end() && report->second.point_in_world) {
        const Eigen::Vector3d p = preview_camera->second.inverse() * *report->second.point_in_world;
        if (p.z() > 1.0) k.predicted = f->camera.intrinsics.project(p);
      }
      keypoints.push_back(k);
    }
  }
  const cv::Mat drawn = annotation::drawAnnotationOverlay(f->colour, f->depth_mm, f->camera.intrinsics, instances, keypoints);
  const QImage image = ImageView::fromBgr(drawn);
  image_view_->setImage(image);
  magnifier_->setSource(image);
}

void AnnotationPanel::refresh3d() {
  if (!dataset_ || im_id_ < 0) return;
  const Frame* f = frame(im_id_);
  if (f == nullptr) return;
  const auto world_from_cam = worldFromCam(im_id_);
  const bool fused = instances_->fusedCloud() && world_from_cam.has_value();
  CloudKey key{im_id_, fused, fused ? session_->project().cameras : std::map<int, annotation::CameraRegistration>{}};
  if (!cloud_key_ || !(*cloud_key_ == key)) {
    ColouredCloud cloud;
    if (fused) {
      // Every registered frame's points, moved into this frame's camera.
      const Rigid3d cam_from_world = world_from_cam->inverse();
      for (const auto& [im_id, camera] : session_->project().cameras) {
        const Frame* other = frame(im_id);
        if (other == nullptr || !other->hasDepth()) continue;
        ColouredCloud part = backProjectDepth(other->depth_mm, other->camera.intrinsics, other->colour, 4);
        const Rigid3d cam_from_other = cam_from_world * camera.world_from_cam;
        for (auto& p : part.points) p = (cam_from_other * p.cast<double>()).cast<float>();
        cloud.points.insert(cloud.points.end(), part.points.begin(), part.points.end());
        cloud.colours.insert(cloud.colours.end(), part.colours.begin(), part.colours.end());
      }
    } else if (f->hasDepth()) {
      cloud = backProjectDepth(f->depth_mm, f->camera.intrinsics, f->colour, 2);
    }
    view_3d_->setCloud(cloud);
    cloud_key_ = key;
  }
  std::vector<PlacedMesh> meshes;
  mesh_instances_.clear();
  std::optional<Rigid3d> selected_pose;
  std::shared_ptr<const ObjectModel> selected_model;
  if (world_from_cam) {
    for (const auto& [id, instance] : session_->project().instances) {
      auto m = model(instance.obj_id);
      if (!m) continue;
      const Rigid3d pose = annotation::camFromModel(*world_from_cam, instance.world_from_model);
      const bool selected = id == instances_->selected();
      meshes.push_back({m, pose, instanceColour(id), true, selected ? 0.95 : 0.6, false});
      mesh_instances_.push_back(id);
      if (selected) {
        selected_pose = pose;
        selected_model = m;
      }
    }
    // Proposals as wireframes (never picked: mesh_instances_ covers the instances only).
    for (const auto& [id, proposal] : session_->project().proposals) {
      auto m = model(proposal.obj_id);
      if (!m) continue;
      meshes.push_back({m, annotation::camFromModel(*world_from_cam, proposal.world_from_model), kProposalColour, true,
                        id == proposals_->selected() ? 1.0 : 0.7, true});
    }
  }
  view_3d_->setMeshes(meshes);
  // The pick tools click on the mesh itself: the gizmo's box around it would catch the clicks.
  const bool picking = tool_ == Tool::kPointPairs || tool_ == Tool::kImagePoints;
  if (selected_pose && !dragging_cam_from_model_ && !picking) {
    gizmo_->attach(selected_model.get(), *selected_pose);
  } else if (!selected_pose || picking) {
    gizmo_->detach();
  }
}

void AnnotationPanel::refreshDifferenceMap() {
  const auto pose = camFromModel(instances_->selected());
  const Frame* f = im_id_ >= 0 && dataset_ ? frame(im_id_) : nullptr;
  if (!pose || f == nullptr || !f->hasDepth()) {
    difference_view_->setPlaceholder(f != nullptr && !f->hasDepth() ? "This frame has no depth"
                                                                     : "Select an instance in a registered frame");
    instances_->showFit(instances_->selected() == 0 ? "No instance selected" : "This frame is not registered");
    return;
  }
  const auto& instance = session_->project().instances.at(instances_->selected());
  const auto m = model(instance.obj_id);
  if (!m) return;
  constexpr double kRange = 20.0;
  const cv::Mat difference = annotation::depthDifferenceMap(*m, *pose, f->depth_mm, f->camera.intrinsics);
  cv::Mat shown = annotation::colouriseDepthDifference(difference, kRange);
  // Where the map is undefined, the frame dimmed, so the map is seen in its place.
  for (int v = 0; v < shown.rows; ++v) {
    const float* d = difference.ptr<float>(v);
    const cv::Vec3b* c = f->colour.ptr<cv::Vec3b>(v);
    cv::Vec3b* o = shown.ptr<cv::Vec3b>(v);
    for (int u = 0; u < shown.cols; ++u) {
      if (!std::isfinite(d[u])) o[u] = c[u] / 2;
    }
  }
  difference_view_->setImage(ImageView::fromBgr(shown));
  difference_view_->setLegend(ImageView::fromBgr(annotation::depthDifferenceColourBar(256).clone()).mirrored(false, true),
                              -kRange, kRange, "mm");
  // Fit feedback always available: how well the rendered surface agrees where it is seen.
  std::vector<float> close;
  int defined = 0;
  for (int v = 0; v < difference.rows; ++v) {
    const float* d = difference.ptr<float>(v);
    for (int u = 0; u < difference.cols; ++u) {
      if (std::isfinite(d[u])) {
        ++defined;
        if (std::abs(d[u]) < 15.0f) close.push_back(std::abs(d[u]));
      }
    }
  }
  QString text = QString("Instance #%1 in this frame: ").arg(instances_->selected());
  if (defined == 0) {
    text += "not seen";
  } else {
    std::nth_element(close.begin(), close.begin() + close.size() / 2, close.end());
    text += QString("%1% of %2 px within 15 mm of the measured depth, median |difference| %3 mm")
                .arg(100.0 * close.size() / defined, 0, 'f', 0).arg(defined)
                .arg(close.empty() ? 0.0 : close[close.size() / 2], 0, 'f', 1);
  }
  const auto fit = instances_->fitOf(instances_->selected());
  if (fit) {
    text += QString("\nICP: RMSE %1 mm, inliers %2% (%3 model / %4 scene points)")
                .arg(fit->rmse_mm, 0, 'f', 2).arg(100.0 * fit->inlier_fraction, 0, 'f', 0)
                .arg(fit->model_points).arg(fit->scene_points);
  }
  instances_->showFit(text);
}

}  // namespace lchf::widgets
