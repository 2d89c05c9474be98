#include "sim/world/model_checks.h"

namespace restock {

double MjDataBytesBound(const mjModel* m) {
  const double njmax = m->njmax, nv = m->nv;
  // Per constraint row: 10 ints and 14 doubles; per row and dof: efc_J, efc_JT and their column
  // indices; per pair of rows: efc_AR and its column indices.
  const double constraints = njmax * (10 * 4 + 14 * 8) + njmax * nv * 24 + njmax * njmax * 12;
  const double contacts = static_cast<double>(m->nconmax) * sizeof(mjContact);
  const double stack = 8.0 * m->nstack + 8.0 * m->nuserdata;
  // Everything sized by bodies, joints, geoms, ...: not more than four times the model's own
  // buffer, which holds the same counts' constants, plus 1 MB of alignment and small arrays.
  const double per_element = 4.0 * m->nbuffer + (1 << 20);
  return constraints + contacts + stack + per_element;
}

Status CheckModelSizes(const mjModel* m, const std::string& file) {
  const double bytes = MjDataBytesBound(m);
  if (bytes <= kMaxMjDataBytes) return Status::Ok();
  return MakeError(ErrorCode::kInvalidArgument,
                   file + ": the model's simulation state would take up to " + std::to_string(bytes / (1 << 20)) +
                       " MB (size njmax " + std::to_string(m->njmax) + ", nconmax " + std::to_string(m->nconmax) +
                       ", nstack " + std::to_string(m->nstack) + ", nuserdata " + std::to_string(m->nuserdata) +
                       "), over the " + std::to_string(static_cast<int>(kMaxMjDataBytes / (1 << 20))) + " MB limit");
}

}  // namespace restock
