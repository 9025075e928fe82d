#pragma once
// Glue between the project and the registration: the project's keypoints as sightings, and a
// registration result written back as camera registrations.
#include <vector>

#include "annotation/camera_tracking.h"
#include "annotation/project.h"
#include "dataset/dataset.h"
#include "annotation/sequence_registration.h"

namespace lchf::annotation {

// Every observation that has a 3D point (clicks with no depth under them cannot be used).
std::vector<KeypointSighting> sightingsOf(const AnnotationProject& project);

// Sets the camera of every registered frame. The registration's world is the reference camera;
// when the project already has a world (the reference is registered, e.g. imported), the result
// is anchored to it so instances already placed stay where they are.
void applyRegistration(AnnotationProject* project, const RegistrationResult& result, const std::string& timestamp);

// As applyRegistration, for automatic tracking: every tracked frame's camera (provenance
// "tracked"); frames the tracking failed on keep the camera they had.
void applyTracking(AnnotationProject* project, const TrackingResult& result, const std::string& timestamp);

// The frames of a scene as the tracking reads them (colour, depth, intrinsics), in image order;
// frames without a depth image are included with an empty depth (reported as failed).
std::vector<TrackingFrame> trackingFramesOf(const Dataset& dataset, int scene_id, ProgressSink* progress = nullptr);

}  // namespace lchf::annotation
