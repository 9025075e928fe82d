#pragma once
// An object's 3D model: a triangle mesh in millimetres in the model frame, with optional
// per-vertex normals and colours, plus the quantities the detector and evaluation need.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace lchf {

struct ObjectModel {
  int obj_id = 0;
  std::vector<Eigen::Vector3f> vertices;        // model frame, millimetres
  std::vector<Eigen::Vector3f> normals;         // empty or one per vertex, unit length
  std::vector<std::array<uint8_t, 3>> colours;  // empty or one RGB per vertex
  std::vector<std::array<int, 3>> faces;        // indices into vertices
  // Which way the faces' winding (right-hand rule) points, where it was measured that the mesh
  // is closed enough for its back faces never to show (render/face_winding.h): the rasteriser
  // then skips them. kUnknown (what every loaded mesh has) draws every face.
  enum class Winding { kUnknown, kOutward, kInward };
  Winding winding = Winding::kUnknown;

  Eigen::Vector3f bboxMin() const;
  Eigen::Vector3f bboxSize() const;
  Eigen::Vector3f bboxCentre() const;  // the point the detector votes for and the gizmo turns about
  // Largest vertex-to-vertex distance, exact (the BOP definition of the diameter).
  double diameter() const;
  // Computes per-vertex normals (area-weighted face normals) when the file had none.
  void computeNormalsIfMissing();
};

// Loads PLY (with vertex colours and normals), OBJ, STL and the other formats assimp reads.
// Throws DataError: kMissingFile, kBadModel (assimp's own message, or no faces / no vertices,
// non-finite coordinates, indices out of range).
ObjectModel loadObjectModel(const std::filesystem::path& path, int obj_id = 0);

// Writes a binary little-endian PLY with normals and colours (when present), atomically.
void saveObjectModelPly(const std::filesystem::path& path, const ObjectModel& model);

// Exact diameter of a point set. Hand-written: neither PCL nor OpenCV gives the exact largest
// pairwise distance. Candidates are pruned with a bounding-sphere bound before brute force,
// which takes a 6,000-vertex model from 18 M pair tests to a few thousand.
double pointSetDiameter(const std::vector<Eigen::Vector3f>& points);

// FNV-1a over the mesh's vertices and faces: the key of the per-mesh caches (two meshes with
// the same content share their entries; a freed mesh whose address another reuses never
// returns the wrong one).
uint64_t meshFingerprint(const ObjectModel& model);

}  // namespace lchf
