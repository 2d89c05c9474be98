// PC-models from users' files (paper, section 2.2): a PCD is read as it is; a mesh (STL, OBJ, PLY)
// is sampled to a PC-model with normals as our own assets are. A model's label is its file name
// without the extension.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/mesh.h"
#include "core/perception/perception_types.h"

namespace restock {

/// Reads a triangle mesh: STL, OBJ or PLY (our own readers, core/io/mesh_formats.h), at most
/// kMaxMeshFileBytes. Errors name the file and the problem.
Expected<TriangleMesh> ReadMeshFile(const std::string& path);

struct LabelledModel {
  std::string label;
  std::string path;
  OrientedCloud cloud;  // with normals: from the file, from the mesh, or pointing away from the centroid
  bool normals_estimated = false;  // true when the PCD had none and we oriented them outwards
};

/// Every model named by `paths`: files, or folders whose *.pcd, *.stl, *.obj and *.ply files are
/// all taken (in a folder, a PCD wins over a mesh of the same name). Errors: a missing path, an unreadable or empty model, a duplicate label, no model.
Expected<std::vector<LabelledModel>> LoadModels(const std::vector<std::string>& paths);

}  // namespace restock
