// PCL translation unit: our OPRANSAC. The same Algorithm 1 (gamma sweep per cluster, fitness of
// equation 2, best cluster wins, delta_fit), organised for speed and robustness
// (docs/perception.md):
//  - correspondences found once per model-cluster pair (the gamma_max nearest model features of
//    every cluster point, one batched query) and reused by every gamma of the sweep;
//  - every (cluster, gamma) run is an independent task with its own seeded stream, run in
//    parallel, so the result is the same on any number of threads;
//  - samples come from the cluster, and PCL's prerejection is applied while pairing them;
//  - hypotheses are scored as clusters are chosen (visible fitness x coverage) on dilated
//    occupancy grids, with a bail-out once they cannot come near the best; a run stops when it
//    has not improved for a while; its best distinct poses are re-fitted and scored exactly.
#include <flann/flann.hpp>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <cmath>
#include <random>
#include <tuple>

#include "core/geometry/mesh.h"
#include "core/perception/grid_search.h"
#include "core/perception/opransac.h"
#include "core/perception/resting_poses.h"

namespace restock {
namespace {

constexpr size_t kFpfhBins = std::tuple_size<Fpfh>::value;
// Each run keeps its best few distinct poses (ours): on boxes the top count is often a pose slid
// along a face or turned onto a similar one, and the verification can only pick what was kept.
constexpr int kKeptPerRun = 3;
constexpr int kKeptPerCluster = 6;
// Two poses are distinct when the model's centre moves 10 mm or the rotation differs by 20 deg.
constexpr float kDistinctMetres = 0.010f;
constexpr float kDistinctRadians = 0.35f;

// Cells within the inlier distance of some cluster point: scoring a point is one lookup.
class DilatedGrid {
 public:
  DilatedGrid(const std::vector<Eigen::Vector3f>& points, float radius) : cell_(radius / 2) {
    Eigen::AlignedBox3f box;
    for (const auto& p : points) box.extend(p);
    origin_ = box.min() - Eigen::Vector3f::Constant(radius + cell_);
    const Eigen::Vector3f extent = box.max() - origin_ + Eigen::Vector3f::Constant(radius + cell_);
    dims_ = (extent / cell_).array().ceil().cast<int>().max(1);
    occupied_.assign(static_cast<size_t>(dims_.x()) * dims_.y() * dims_.z(), 0);
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    for (const auto& p : points) {
      const Eigen::Vector3i c = ((p - origin_) / cell_).array().floor().cast<int>();
      for (int dz = -reach; dz <= reach; ++dz)
        for (int dy = -reach; dy <= reach; ++dy)
          for (int dx = -reach; dx <= reach; ++dx) {
            const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
            const Eigen::Vector3f centre = origin_ + (q.cast<float>().array() + 0.5f).matrix() * cell_;
            if ((centre - p).norm() <= radius && Inside(q)) occupied_[Index(q)] = 1;
          }
    }
  }
  bool Hit(const Eigen::Vector3f& p) const {
    const Eigen::Vector3i q = ((p - origin_) / cell_).array().floor().cast<int>();
    return Inside(q) && occupied_[Index(q)];
  }

 private:
  bool Inside(const Eigen::Vector3i& q) const {
    return (q.array() >= 0).all() && (q.array() < dims_.array()).all();
  }
  size_t Index(const Eigen::Vector3i& q) const {
    return (static_cast<size_t>(q.z()) * dims_.y() + q.y()) * dims_.x() + q.x();
  }
  float cell_;
  Eigen::Vector3f origin_;
  Eigen::Vector3i dims_;
  std::vector<uint8_t> occupied_;
};

struct PairData {
  std::vector<int> nearest;  // per cluster point, gamma_max model indices, nearest feature first
  int k = 0;                 // entries per cluster point
  std::unique_ptr<DilatedGrid> grid;
  std::unique_ptr<GridSearch<pcl::PointXYZ>> nearest_point;  // exact scoring
  pcl::PointCloud<pcl::PointXYZ>::Ptr target;
};

Eigen::Isometry3f Kabsch(const Eigen::Matrix3Xf& src, const Eigen::Matrix3Xf& dst) {
  Eigen::Isometry3f X;
  X.matrix() = Eigen::umeyama(src, dst, false);
  return X;
}

// Exact equation-2 inliers of X: model points whose nearest cluster point is within `radius`.
std::vector<std::pair<int, int>> ExactInliers(const OrientedCloud& model, PairData& pair, const Eigen::Isometry3f& X,
                                              float radius) {
  std::vector<std::pair<int, int>> out;
  int idx = 0;
  float d2 = 0;
  for (size_t i = 0; i < model.size(); ++i)
    if (pair.nearest_point->Nearest(X * model.points[i], radius, idx, d2)) out.emplace_back(static_cast<int>(i), idx);
  return out;
}

// Fraction of the cluster's points within `radius` of the model placed at X_CM.
double Coverage(const GridSearch<pcl::PointXYZ>& model_points, const OrientedCloud& cluster,
                const Eigen::Isometry3f& X_CM, float radius) {
  if (cluster.size() == 0) return 0;
  const Eigen::Isometry3f X_MC = X_CM.inverse();
  int idx = 0;
  float d2 = 0;
  size_t near = 0;
  for (const auto& p : cluster.points) near += model_points.Nearest(X_MC * p, radius, idx, d2);
  return static_cast<double>(near) / cluster.size();
}

// One pose's exact equation-2 fitness after a re-fit to its inliers, and our score: how well the
// model explains what the camera can see of it (inliers among the model points facing the
// viewpoint) times how much of the cluster it explains.
ClusterAlignment Evaluate(const DescribedCloud& model, const GridSearch<pcl::PointXYZ>& model_grid,
                          const OrientedCloud& cluster, PairData& pair, Eigen::Isometry3f X, float radius,
                          const Viewpoint& viewpoint) {
  const auto& sp = model.cloud.points;
  const size_t n = sp.size();
  auto inliers = ExactInliers(model.cloud, pair, X, radius);
  if (inliers.size() >= 3) {
    Eigen::Matrix3Xf S(3, inliers.size()), T(3, inliers.size());
    for (size_t k = 0; k < inliers.size(); ++k) {
      S.col(k) = sp[inliers[k].first];
      T.col(k) = cluster.points[inliers[k].second];
    }
    const Eigen::Isometry3f refit = Kabsch(S, T);
    auto refit_inliers = ExactInliers(model.cloud, pair, refit, radius);
    if (refit_inliers.size() > inliers.size()) {
      X = refit;
      inliers = std::move(refit_inliers);
    }
  }
  ClusterAlignment a;
  a.inliers = static_cast<int>(inliers.size());
  a.fitness = static_cast<double>(inliers.size()) / n;
  std::vector<char> inlier(n, 0);
  for (const auto& pr : inliers) inlier[pr.first] = 1;
  size_t facing = 0, expected = 0, hits = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto seen = viewpoint.Classify(X * sp[i], X.linear() * model.cloud.normals[i]);
    facing += seen != Viewpoint::Seen::kBackFacing;
    expected += seen == Viewpoint::Seen::kExpected;
    hits += seen == Viewpoint::Seen::kExpected && inlier[i];
  }
  a.visible_fitness = VisibleFitness(hits, expected, facing);
  a.coverage = Coverage(model_grid, cluster, X, radius);
  a.score = a.visible_fitness * a.coverage;
  a.X_CM = X.matrix();
  return a;
}

bool SamePose(const Eigen::Isometry3f& a, const Eigen::Isometry3f& b, const Eigen::Vector3f& centre) {
  return (a * centre - b * centre).norm() < kDistinctMetres &&
         Eigen::AngleAxisf(a.linear().transpose() * b.linear()).angle() < kDistinctRadians;
}

// The best few mutually distinct poses by score, best first: a new pose replaces a worse one it
// duplicates, and is dropped when a better duplicate is already kept.
struct TopPoses {
  std::vector<std::pair<double, Eigen::Isometry3f>> kept;
  void Offer(double count, const Eigen::Isometry3f& X, const Eigen::Vector3f& centre, int capacity) {
    for (auto& k : kept)
      if (SamePose(k.second, X, centre)) {
        if (count > k.first) k = {count, X};
        Sort();
        return;
      }
    if (static_cast<int>(kept.size()) < capacity) kept.emplace_back(count, X);
    else if (count > kept.back().first) kept.back() = {count, X};
    Sort();
  }
  double Best() const { return kept.empty() ? 0.0 : kept.front().first; }

 private:
  void Sort() {
    std::stable_sort(kept.begin(), kept.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  }
};

// FNV-1a over a cloud's coordinates: the same cloud gives the same key wherever it is passed.
uint64_t ContentKey(const std::vector<Eigen::Vector3f>& points) {
  uint64_t h = 0xcbf29ce484222325ull ^ points.size();
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) {
      uint32_t bits;
      std::memcpy(&bits, &p[k], sizeof bits);
      h = (h ^ bits) * 0x100000001b3ull;
    }
  return h;
}

// Scores a hypothesis as the final choice does (ours): the visible fitness (inliers among the
// model points facing the viewpoint, on the cluster's dilated grid) times the coverage (cluster
// points near the model, on the model's dilated grid). A pose whose visible fitness over a fixed
// random sample already falls short of the best score, or of the inlier fraction, is dropped
// before the full count: the coverage can only lower it.
class HypothesisScorer {
 public:
  HypothesisScorer(const OrientedCloud& model, float radius, const Viewpoint& viewpoint,
                   double inlier_fraction, int bail_out_sample, uint64_t seed)
      : model_(model), model_grid_(model.points, radius), viewpoint_(viewpoint), inlier_fraction_(inlier_fraction) {
    order_.resize(model.size());
    for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    std::mt19937_64 shuffle(seed ^ 0x5bd1e995ull);
    for (size_t i = order_.size() - 1; i > 0; --i)
      std::swap(order_[i], order_[static_cast<size_t>(UnitFromBits(shuffle()) * (i + 1))]);
    sample_ = std::min(bail_out_sample, static_cast<int>(order_.size()));
  }

  // 0 when the pose is dropped.
  double Score(const Eigen::Isometry3f& X, const PairData& pair, const std::vector<Eigen::Vector3f>& cluster,
               double best) const {
    size_t facing = 0, expected = 0, hits = 0;
    const double floor = std::max(0.8 * best, inlier_fraction_);
    for (size_t k = 0; k < order_.size(); ++k) {
      if (static_cast<int>(k) == sample_ && VisibleFitness(hits, expected, facing) < floor) return 0;
      const int i = order_[k];
      const Eigen::Vector3f p = X * model_.points[i];
      const auto seen = viewpoint_.Classify(p, X.linear() * model_.normals[i]);
      facing += seen != Viewpoint::Seen::kBackFacing;
      if (seen != Viewpoint::Seen::kExpected) continue;
      ++expected;
      hits += pair.grid->Hit(p);
    }
    const double visible_fitness = VisibleFitness(hits, expected, facing);
    if (visible_fitness < floor) return 0;
    const Eigen::Isometry3f X_inv = X.inverse();
    size_t covered = 0;
    for (const auto& q : cluster) covered += model_grid_.Hit(X_inv * q);
    return visible_fitness * static_cast<double>(covered) / cluster.size();
  }

 private:
  const OrientedCloud& model_;
  DilatedGrid model_grid_;
  const Viewpoint& viewpoint_;
  double inlier_fraction_;
  std::vector<int> order_;
  int sample_ = 0;
};

class FastOpransac final : public Opransac {
 public:
  std::string Name() const override { return "fast"; }
  bool VerifiesCandidates() const override { return true; }

  Expected<OpransacResult> Run(const DescribedCloud& model, const std::vector<DescribedCloud>& clusters,
                               const OpransacConfig& c,
                               const Viewpoint& viewpoint) const override {
    const size_t n = model.cloud.size();
    if (n < static_cast<size_t>(c.num_samples) || model.features.size() != n)
      return MakeError(ErrorCode::kInvalidArgument, "OPRANSAC: the PC-model has " + std::to_string(n) +
                                                        " described points, too few to align");
    if (clusters.empty()) return MakeError(ErrorCode::kInvalidArgument, "OPRANSAC: no cluster to align to");
    const int gamma_max = c.gamma0 + (c.gamma_steps - 1) * c.delta_gamma;
    const float radius = static_cast<float>(c.inlier_distance_m);

    // Correspondences once per model-cluster pair, reused across the gamma sweep.
    std::vector<float> model_features(n * kFpfhBins);
    for (size_t i = 0; i < n; ++i) std::copy(model.features[i].begin(), model.features[i].end(), &model_features[i * kFpfhBins]);
    flann::Index<flann::L2_Simple<float>> feature_index(flann::Matrix<float>(model_features.data(), n, kFpfhBins),
                                                        flann::KDTreeSingleIndexParams(15));
    feature_index.buildIndex();
    std::vector<PairData> pairs(clusters.size());
#pragma omp parallel for schedule(dynamic)
    for (int j = 0; j < static_cast<int>(clusters.size()); ++j) {
      const DescribedCloud& t = clusters[j];
      if (t.cloud.size() < static_cast<size_t>(c.num_samples)) continue;
      // One batch query (FLANN opens a thread team per call): every cluster point's nearest
      // model features.
      const size_t m = t.features.size();
      const int k = std::min<int>(gamma_max, static_cast<int>(n));
      std::vector<float> queries(m * kFpfhBins);
      for (size_t i = 0; i < m; ++i) std::copy(t.features[i].begin(), t.features[i].end(), &queries[i * kFpfhBins]);
      pairs[j].k = k;
      pairs[j].nearest.resize(m * k);
      std::vector<float> d2(m * k);
      flann::Matrix<int> indices(pairs[j].nearest.data(), m, k);
      flann::Matrix<float> distances(d2.data(), m, k);
      flann::SearchParams params(-1, 0.0f, true);
      params.cores = 1;
      feature_index.knnSearch(flann::Matrix<float>(queries.data(), m, kFpfhBins), indices, distances, k, params);
      pairs[j].grid = std::make_unique<DilatedGrid>(t.cloud.points, radius);
      pairs[j].target = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      pairs[j].target->resize(t.cloud.size());
      for (size_t k2 = 0; k2 < t.cloud.size(); ++k2) (*pairs[j].target)[k2].getVector3fMap() = t.cloud.points[k2];
      pairs[j].nearest_point = std::make_unique<GridSearch<pcl::PointXYZ>>(radius);
      pairs[j].nearest_point->setInputCloud(pairs[j].target);
    }

    // The model's own k-d tree scores coverage: cluster points are moved into the model frame.
    auto model_points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    model_points->resize(n);
    for (size_t i = 0; i < n; ++i) (*model_points)[i].getVector3fMap() = model.cloud.points[i];
    GridSearch<pcl::PointXYZ> model_grid(radius);
    model_grid.setInputCloud(model_points);

    const HypothesisScorer scorer(model.cloud, radius, viewpoint, c.inlier_fraction, c.bail_out_sample, c.seed);

    // Every (cluster, gamma) run is a task with its own stream, keyed by the cluster's points, not
    // its place in the list: a cluster aligned alone gets what it gets among the others.
    std::vector<uint64_t> keys(clusters.size());
    for (size_t j = 0; j < clusters.size(); ++j) keys[j] = ContentKey(clusters[j].cloud.points);
    const int tasks = static_cast<int>(clusters.size()) * c.gamma_steps;
    std::vector<std::vector<ClusterAlignment>> runs(tasks);
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (const auto& p : model.cloud.points) centre += p / static_cast<float>(n);
#pragma omp parallel for schedule(dynamic)
    for (int task = 0; task < tasks; ++task) {
      const int j = task / c.gamma_steps, step = task % c.gamma_steps;
      PairData& pair = pairs[j];
      if (pair.nearest.empty()) continue;
      const int gamma = std::min(c.gamma0 + step * c.delta_gamma, pair.k);
      std::mt19937_64 rng(c.seed * 0x9e3779b97f4a7c15ull + keys[j] * 0xbf58476d1ce4e5b9ull +
                          static_cast<uint64_t>(step) * 0x94d049bb133111ebull + 1);
      const auto& tp = clusters[j].cloud.points;
      const auto& sp = model.cloud.points;
      int since_best = 0;
      TopPoses top;
      const float min_edge = 2 * radius;  // shorter triangles fix the rotation poorly
      auto agree = [&](float ls, float lt) { return std::min(ls, lt) >= c.similarity_threshold * std::max(ls, lt); };
      auto candidate = [&](int t, int g) { return pair.nearest[static_cast<size_t>(t) * pair.k + g]; };
      std::vector<int> valid;
      valid.reserve(gamma);
      for (int it = 0; it < c.max_iterations && since_best < c.patience; ++it) {
        // Samples are drawn from the cluster (every cluster point is a view of the product; a
        // model point may be hidden), each paired with one of its gamma nearest model features.
        // The prerejection (PCL's: the triangles' edges agree within the similarity) is applied
        // while pairing: the second and third model points are drawn among the candidates that
        // pass it, so no hypothesis is built only to be rejected.
        int si[3], ti[3];
        for (int k = 0; k < 3; ++k) ti[k] = static_cast<int>(UnitFromBits(rng()) * tp.size());
        const float lt01 = (tp[ti[0]] - tp[ti[1]]).norm(), lt12 = (tp[ti[1]] - tp[ti[2]]).norm(),
                    lt20 = (tp[ti[2]] - tp[ti[0]]).norm();
        if (std::min({lt01, lt12, lt20}) < min_edge) continue;
        si[0] = candidate(ti[0], static_cast<int>(UnitFromBits(rng()) * gamma));
        valid.clear();
        for (int g = 0; g < gamma; ++g) {
          const int s1 = candidate(ti[1], g);
          if (s1 != si[0] && agree((sp[s1] - sp[si[0]]).norm(), lt01)) valid.push_back(s1);
        }
        if (valid.empty()) continue;
        si[1] = valid[static_cast<size_t>(UnitFromBits(rng()) * valid.size())];
        valid.clear();
        for (int g = 0; g < gamma; ++g) {
          const int s2 = candidate(ti[2], g);
          if (s2 != si[0] && s2 != si[1] && agree((sp[s2] - sp[si[1]]).norm(), lt12) &&
              agree((sp[s2] - sp[si[0]]).norm(), lt20))
            valid.push_back(s2);
        }
        if (valid.empty()) continue;
        si[2] = valid[static_cast<size_t>(UnitFromBits(rng()) * valid.size())];
        ++since_best;
        Eigen::Matrix3Xf S(3, 3), T(3, 3);
        for (int k = 0; k < 3; ++k) {
          S.col(k) = sp[si[k]];
          T.col(k) = tp[ti[k]];
        }
        const Eigen::Isometry3f X = Kabsch(S, T);
        const double score = scorer.Score(X, pair, clusters[j].cloud.points, top.Best());
        if (score <= 0) continue;
        if (score > top.Best()) since_best = 0;
        top.Offer(score, X, centre, kKeptPerRun);
      }
      for (const auto& kept : top.kept) {
        ClusterAlignment a = Evaluate(model, model_grid, clusters[j].cloud, pair, kept.second, radius, viewpoint);
        if (a.visible_fitness < c.inlier_fraction) continue;
        a.best_gamma = gamma;
        runs[task].push_back(a);
      }
    }

    // Ours: where the triangles explain a cluster poorly, the poses of the product standing on the
    // support plane compete with theirs (a good triangle pose is kept as it was found).
    std::vector<std::vector<ClusterAlignment>> resting(clusters.size());
#pragma omp parallel for schedule(dynamic)
    for (int j = 0; j < static_cast<int>(clusters.size()); ++j) {
      if (pairs[j].nearest.empty()) continue;
      double found = 0;
      for (int step = 0; step < c.gamma_steps; ++step)
        for (const auto& a : runs[j * c.gamma_steps + step]) found = std::max(found, a.score);
      if (found >= c.resting.below_score) continue;
      for (const auto& X : RestingPoseStarts(model.cloud, clusters[j].cloud, viewpoint, c.resting)) {
        ClusterAlignment a = Evaluate(model, model_grid, clusters[j].cloud, pairs[j], Eigen::Isometry3f(X), radius, viewpoint);
        if (a.visible_fitness >= c.inlier_fraction) resting[j].push_back(a);
      }
    }

    // Reduce in index order (Algorithm 1, lines 18-21): per cluster the best score wins, the first
    // of equals; the next distinct poses are kept as its alternatives.
    std::vector<ClusterAlignment> per_cluster(clusters.size());
    for (size_t j = 0; j < clusters.size(); ++j) {
      std::vector<ClusterAlignment> all = resting[j];
      for (int step = 0; step < c.gamma_steps; ++step)
        for (const auto& a : runs[j * c.gamma_steps + step]) all.push_back(a);
      std::stable_sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.score > y.score; });
      std::vector<Eigen::Isometry3f> chosen;
      for (const auto& a : all) {
        const Eigen::Isometry3f X(a.X_CM);
        if (std::any_of(chosen.begin(), chosen.end(), [&](const auto& y) { return SamePose(X, y, centre); })) continue;
        if (chosen.empty()) per_cluster[j] = a;
        per_cluster[j].alternatives.push_back(a.X_CM);
        chosen.push_back(X);
        if (static_cast<int>(chosen.size()) == kKeptPerCluster) break;
      }
    }
    return ChooseCluster(std::move(per_cluster), c.fitness_threshold);
  }
};

}  // namespace

std::unique_ptr<Opransac> MakeFastOpransac() { return std::make_unique<FastOpransac>(); }

}  // namespace restock
