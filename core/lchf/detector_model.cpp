#include "lchf/detector_model.h"

#include <cmath>
#include <stdexcept>

#include "lchf/near_symmetry.h"
#include "lchf/winding_cache.h"
#include "model/mesh_decimation.h"

namespace lchf::detector {
namespace {

// A mesh of at most this many triangles is rendered as it is: it is as coarse as the copy would
// be (the bundled procedural objects, whose colours change sharply from face to face, would lose
// them to the clustering).
constexpr size_t kCoarseMeshFaces = 5000;

bool verifies(const ObjectModel* mesh, const DetectorOptions& o) { return mesh != nullptr && o.verification.verify_rotations > 0; }

// The trees a detection with `o` keeps of a forest of `count` (0: every one).
int treesUsed(const DetectorOptions& o, size_t count) {
  return o.descent.trees > 0 && static_cast<size_t>(o.descent.trees) < count ? o.descent.trees : 0;
}

}  // namespace

std::string DetectorModel::mismatch(const DetectorOptions& o) const {
  if (trees != treesUsed(o, forest_trees)) return "descent.trees";
  if (verification != verifies(mesh.get(), o)) return "verification (verification.verify_rotations)";
  if (!verification) return "";
  if (pose_search != (o.search.pose_search > 0)) return "search.pose_search";
  if (render_cell != o.verification.render_cell) return "verification.render_cell";
  if (axis_turns != (o.turns.axis_turns > 1 ? o.turns.axis_turns : 0)) return "turns.axis_turns";
  if (quarter_turns != o.turns.quarter_turns) return "turns.quarter_turns";
  return "";
}

DetectorModel prepareDetectorModel(std::shared_ptr<const Forest> forest, std::shared_ptr<const ObjectModel> mesh,
                                   const DetectorOptions& options) {
  if (forest == nullptr) throw std::invalid_argument("prepareDetectorModel: no forest");
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  DetectorModel m;
  m.forest_trees = forest->trees.size();
  m.trees = treesUsed(options, m.forest_trees);
  if (m.trees > 0) {
    auto trimmed = std::make_shared<Forest>(*forest);
    trimmed->trees.resize(static_cast<size_t>(m.trees));
    forest = std::move(trimmed);
  }
  m.forest = std::move(forest);
  m.mesh = std::move(mesh);
  m.verification = verifies(m.mesh.get(), options);
  if (!m.verification) return m;
  const ObjectModel& model = *m.mesh;
  m.pose_search = options.search.pose_search > 0;
  m.render_cell = options.verification.render_cell;
  m.axis_turns = options.turns.axis_turns > 1 ? options.turns.axis_turns : 0;
  m.quarter_turns = options.turns.quarter_turns;
  if (m.pose_search) m.search_table = loadOrBuildPoseSearchTable(model);
  ObjectModel render_mesh = options.verification.render_cell > 0.0 && model.faces.size() > kCoarseMeshFaces
                                ? clusterVertices(model, options.verification.render_cell * m.forest->diameter_mm)
                                : model;
  // The renders skip the back faces where the mesh measurably never shows them (about half of
  // the faces that reach the rasteriser's set-up; render/face_winding.h), measured once per mesh
  // (lchf/winding_cache.h).
  render_mesh.winding = measuredWinding(render_mesh);
  m.render_mesh = std::make_shared<const ObjectModel>(std::move(render_mesh));
  if (m.axis_turns > 1) {
    if (const std::optional<RevolutionAxis> axis = revolutionAxisFor(model)) {
      for (int t = 1; t < m.axis_turns; ++t) m.candidate_turns.push_back(turnAbout(*axis, 2.0 * M_PI * t / m.axis_turns));
    }
  }
  if (m.quarter_turns) {
    for (const Rigid3d& turn : principalQuarterTurns(model)) m.candidate_turns.push_back(turn);
  }
  return m;
}

}  // namespace lchf::detector
