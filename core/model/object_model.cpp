#include "model/object_model.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>

#include "model/ply_check.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf {
namespace fs = std::filesystem;

Eigen::Vector3f ObjectModel::bboxMin() const {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  for (const auto& v : vertices) lo = lo.cwiseMin(v);
  return vertices.empty() ? Eigen::Vector3f::Zero() : lo;
}

Eigen::Vector3f ObjectModel::bboxCentre() const { return bboxMin() + 0.5f * bboxSize(); }

Eigen::Vector3f ObjectModel::bboxSize() const {
  if (vertices.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  for (const auto& v : vertices) hi = hi.cwiseMax(v);
  return hi - bboxMin();
}

double ObjectModel::diameter() const { return pointSetDiameter(vertices); }

void ObjectModel::computeNormalsIfMissing() {
  if (normals.size() == vertices.size()) return;
  normals.assign(vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& f : faces) {
    const Eigen::Vector3f n =
        (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
    for (int i : f) normals[i] += n;  // cross product length = 2 x area: area-weighted
  }
  for (auto& n : normals) {
    const float len = n.norm();
    n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
}

double pointSetDiameter(const std::vector<Eigen::Vector3f>& points) {
  if (points.size() < 2) return 0.0;
  // Lower bound: the farthest point from an arbitrary point, then the farthest from that one.
  auto farthestFrom = [&](const Eigen::Vector3d& p) {
    size_t best = 0;
    double best_d = -1.0;
    for (size_t i = 0; i < points.size(); ++i) {
      const double d = (points[i].cast<double>() - p).squaredNorm();
      if (d > best_d) best_d = d, best = i;
    }
    return best;
  };
  const size_t a = farthestFrom(points[0].cast<double>());
  const size_t b = farthestFrom(points[a].cast<double>());
  double best = (points[a] - points[b]).cast<double>().norm();

  // A point p can only be an end of a longer pair if |p - c| + R > best, where c is the
  // bounding-box centre and R the largest distance of any point from c.
  Eigen::Vector3d lo = points[0].cast<double>(), hi = lo;
  for (const auto& p : points) lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
  const Eigen::Vector3d c = (lo + hi) / 2.0;
  double radius = 0.0;
  std::vector<double> dist_to_c(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    dist_to_c[i] = (points[i].cast<double>() - c).norm();
    radius = std::max(radius, dist_to_c[i]);
  }
  std::vector<Eigen::Vector3d> candidates;
  for (size_t i = 0; i < points.size(); ++i) {
    if (dist_to_c[i] + radius >= best) candidates.push_back(points[i].cast<double>());
  }
  double best_sq = best * best;
  for (size_t i = 0; i < candidates.size(); ++i) {
    for (size_t j = i + 1; j < candidates.size(); ++j) {
      best_sq = std::max(best_sq, (candidates[i] - candidates[j]).squaredNorm());
    }
  }
  return std::sqrt(best_sq);
}

ObjectModel loadObjectModel(const fs::path& path, int obj_id) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DataError(ErrorKind::kMissingFile, path, "", "model file not found");
  checkPlyStructure(path);
  Assimp::Importer importer;
  // No JoinIdenticalVertices: the vertex list must stay the file's own (diameter, BOP tools).
  // ValidateDataStructure refuses faces with indices out of range or absurd vertex counts.
  // No aiProcess_Triangulate: on faces a malformed file had misaligned, its internal assertion
  // aborted the process (four inputs found by tests/fuzz, each a different misalignment), so
  // polygons are fanned below, which is exact for the convex faces of scanned and CAD meshes
  // (BOP's are all triangles); points and lines are skipped.
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    throw DataError(ErrorKind::kBadModel, path, "", std::string("cannot read mesh: ") +
                                                         importer.GetErrorString());
  }
  ObjectModel model;
  model.obj_id = obj_id;
  bool all_have_normals = true, all_have_colours = true;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    all_have_normals &= scene->mMeshes[m]->HasNormals();
    all_have_colours &= scene->mMeshes[m]->HasVertexColors(0);
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int base = static_cast<int>(model.vertices.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& v = mesh->mVertices[i];
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
        throw DataError(ErrorKind::kBadModel, path, "vertex " + std::to_string(base + i),
                        "coordinate is not finite");
      }
      model.vertices.emplace_back(v.x, v.y, v.z);
      if (all_have_normals) {
        const aiVector3D& n = mesh->mNormals[i];
        Eigen::Vector3f normal(n.x, n.y, n.z);
        const float len = normal.norm();
        model.normals.push_back(std::isfinite(len) && len > 0 ? Eigen::Vector3f(normal / len)
                                                              : Eigen::Vector3f::UnitZ());
      }
      if (all_have_colours) {
        const aiColor4D& c = mesh->mColors[0][i];
        auto to8 = [](float x) { return static_cast<uint8_t>(std::clamp(x, 0.0f, 1.0f) * 255.0f + 0.5f); };
        model.colours.push_back({to8(c.r), to8(c.g), to8(c.b)});
      }
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          throw DataError(ErrorKind::kBadModel, path, "face " + std::to_string(f),
                          "vertex index out of range");
        }
      }
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
        model.faces.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[k]),
                               base + static_cast<int>(face.mIndices[k + 1])});
      }
    }
  }
  if (model.vertices.empty()) throw DataError(ErrorKind::kBadModel, path, "", "mesh has no vertices");
  if (model.faces.empty()) throw DataError(ErrorKind::kBadModel, path, "", "mesh has no faces");
  model.computeNormalsIfMissing();
  return model;
}

void saveObjectModelPly(const fs::path& path, const ObjectModel& model) {
  const bool colours = model.colours.size() == model.vertices.size();
  const bool normals = model.normals.size() == model.vertices.size();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by LCHF Studio\n";
  out += "element vertex " + std::to_string(model.vertices.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (colours) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(model.faces.size()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  auto append = [&out](const void* data, size_t size) {
    out.append(static_cast<const char*>(data), size);
  };
  for (size_t i = 0; i < model.vertices.size(); ++i) {
    append(model.vertices[i].data(), 3 * sizeof(float));
    if (normals) append(model.normals[i].data(), 3 * sizeof(float));
    if (colours) append(model.colours[i].data(), 3);
  }
  for (const auto& f : model.faces) {
    const uint8_t three = 3;
    append(&three, 1);
    append(f.data(), 3 * sizeof(int));
  }
  writeFileAtomically(path, out);
}

uint64_t meshFingerprint(const ObjectModel& model) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  mix(model.vertices.data(), model.vertices.size() * sizeof(Eigen::Vector3f));
  mix(model.faces.data(), model.faces.size() * sizeof(std::array<int, 3>));
  return h;
}

}  // namespace lchf
