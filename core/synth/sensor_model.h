#pragma once
// A structured-light depth sensor model (Kinect v1 / PrimeSense-like), because real depth is not
// a clean z-buffer. Every effect has a switch; the defaults are what the generator uses.
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>

#include "geometry/camera.h"

namespace lchf::synth {

struct SensorOptions {
  // Axial noise, sigma = noise_at_1m_mm * (z / 1 m)^2 (Khoshelham and Elberink 2012 measured
  // about 1.4 mm at 1 m, growing with the square of the distance).
  bool depth_noise = true;
  double noise_at_1m_mm = 1.425;
  // Disparity quantisation: depth from a baseline b and 1/8-pixel disparity steps, so the
  // depth step grows as z^2 / (f b) / 8 (about 2.9 mm at 1 m for f = 575 px, b = 75 mm).
  bool quantisation = true;
  double baseline_mm = 75.0;
  double disparity_subpixel = 8.0;
  // Missing depth next to depth discontinuities larger than edge_jump_mm, with this probability
  // per pixel within one pixel of the edge (shadowing of the projector pattern).
  bool edge_dropout = true;
  double edge_jump_mm = 25.0;
  double edge_dropout_probability = 0.6;
  // Missing depth where the surface is seen at a grazing angle: |n . view| below the cosine
  // of grazing_angle_deg.
  bool grazing_dropout = true;
  double grazing_angle_deg = 78.0;
  // Small random holes (specularities, absorbing material): this many discs per frame of
  // radius 1 to hole_max_radius_px.
  bool random_holes = true;
  int holes_per_frame = 30;
  int hole_max_radius_px = 4;
  // Depth shifted sideways against colour (imperfect registration); 0 = registered.
  int lateral_offset_px = 0;
  // Colour: per-channel Gaussian noise (8-bit units), and per-frame lighting changes (light
  // direction within lighting_cone_deg of the default and ambient/diffuse gains of +-20%).
  double colour_noise_sigma = 2.0;
  bool lighting_changes = true;
  double lighting_cone_deg = 30.0;
};

// Applies the depth effects in place. `normals` (CV_32FC3, camera frame) may be empty, which
// turns grazing dropout off.
void applyDepthSensorModel(const SensorOptions& options, const Intrinsics& intrinsics, const cv::Mat& normals,
                           std::mt19937_64& rng, cv::Mat* depth_mm);
void applyColourNoise(const SensorOptions& options, std::mt19937_64& rng, cv::Mat* bgr);

}  // namespace lchf::synth
