#include "core/perception/opransac.h"

namespace restock {

OpransacResult ChooseCluster(std::vector<ClusterAlignment> per_cluster, double fitness_threshold) {
  OpransacResult r;
  for (size_t j = 0; j < per_cluster.size(); ++j) {
    if (per_cluster[j].score > r.score) {
      r.score = per_cluster[j].score;
      r.fitness = per_cluster[j].fitness;
      r.cluster = static_cast<int>(j);
      r.X_CM = per_cluster[j].X_CM;
    }
  }
  r.recognized = r.cluster >= 0 && r.score > fitness_threshold;
  r.per_cluster = std::move(per_cluster);
  return r;
}

Expected<std::unique_ptr<Opransac>> MakeOpransac(const std::string& method) {
  if (method == "paper") return MakePaperOpransac();
  if (method == "fast") return MakeFastOpransac();
  return MakeError(ErrorCode::kNotFound, "unknown OPRANSAC method '" + method + "' (known: paper, fast)");
}

}  // namespace restock
