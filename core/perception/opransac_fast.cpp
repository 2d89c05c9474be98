// PCL translation unit: our OPRANSAC. The same Algorithm 1 (gamma sweep per cluster, fitness of
// equation 2, best cluster wins, delta_fit), organised for speed (docs/perception.md):
//  - feature correspondences found once per model-cluster pair (the gamma_max nearest target
//    features of every model point) and reused by every gamma of the sweep;
//  - every (cluster, gamma) run is an independent task with its own seeded stream, run in
//    parallel, so the result is the same on any number of threads;
//  - hypotheses are scored on a dilated occupancy grid of the cluster (one lookup per point) with
//    a bail-out once they cannot beat the best, and a run stops when it has not improved for a
//    while; the winner is then scored exactly (k-d tree, equation 2) and re-fitted to its inliers.
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/geometry/mesh.h"
#include "core/perception/opransac.h"

namespace restock {
namespace {

// A run stops after this many hypotheses without a better one (ours).
constexpr int kPatience = 3000;
// Hypotheses are first scored on this many points; the full count runs only for promising ones.
constexpr int kBailOutSample = 200;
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
  std::vector<std::vector<int>> nearest;  // per model point: target indices, nearest feature first
  std::unique_ptr<DilatedGrid> grid;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;   // exact scoring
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
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  for (size_t i = 0; i < model.size(); ++i) {
    pcl::PointXYZ q;
    q.getVector3fMap() = X * model.points[i];
    if (pair.tree.nearestKSearch(q, 1, idx, d2) == 1 && d2[0] <= radius * radius)
      out.emplace_back(static_cast<int>(i), idx[0]);
  }
  return out;
}

// Fraction of the cluster's points within `radius` of the model placed at X_CM.
double Coverage(const pcl::KdTreeFLANN<pcl::PointXYZ>& model_tree, const OrientedCloud& cluster,
                const Eigen::Isometry3f& X_CM, float radius) {
  if (cluster.size() == 0) return 0;
  const Eigen::Isometry3f X_MC = X_CM.inverse();
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  size_t near = 0;
  for (const auto& p : cluster.points) {
    pcl::PointXYZ q;
    q.getVector3fMap() = X_MC * p;
    near += model_tree.nearestKSearch(q, 1, idx, d2) == 1 && d2[0] <= radius * radius;
  }
  return static_cast<double>(near) / cluster.size();
}

// One pose's exact equation-2 fitness after a re-fit to its inliers, and our score: how well the
// model explains what the camera can see of it (inliers among the model points facing the
// viewpoint) times how much of the cluster it explains.
ClusterAlignment Evaluate(const DescribedCloud& model, const pcl::KdTreeFLANN<pcl::PointXYZ>& model_tree,
                          const OrientedCloud& cluster, PairData& pair, Eigen::Isometry3f X, float radius,
                          const std::optional<Eigen::Vector3f>& viewpoint) {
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
  size_t visible = 0, visible_in = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = X * sp[i];
    const bool faces = !viewpoint || (X.linear() * model.cloud.normals[i]).dot(*viewpoint - p) > 0;
    visible += faces;
    visible_in += faces && inlier[i];
  }
  a.visible_fitness = visible ? static_cast<double>(visible_in) / visible : 0.0;
  a.coverage = Coverage(model_tree, cluster, X, radius);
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

// Scores a hypothesis as the final choice does (ours): the visible fitness (inliers among the
// model points facing the viewpoint, on the cluster's dilated grid) times the coverage (cluster
// points near the model, on the model's dilated grid). A pose whose visible fitness over a fixed
// random sample already falls short of the best score, or of the inlier fraction, is dropped
// before the full count: the coverage can only lower it.
class HypothesisScorer {
 public:
  HypothesisScorer(const OrientedCloud& model, float radius, const std::optional<Eigen::Vector3f>& viewpoint,
                   double inlier_fraction, uint64_t seed)
      : model_(model), model_grid_(model.points, radius), viewpoint_(viewpoint), inlier_fraction_(inlier_fraction) {
    order_.resize(model.size());
    for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    std::mt19937_64 shuffle(seed ^ 0x5bd1e995ull);
    for (size_t i = order_.size() - 1; i > 0; --i)
      std::swap(order_[i], order_[static_cast<size_t>(UnitFromBits(shuffle()) * (i + 1))]);
    sample_ = std::min(kBailOutSample, static_cast<int>(order_.size()));
  }

  // 0 when the pose is dropped.
  double Score(const Eigen::Isometry3f& X, const PairData& pair, const std::vector<Eigen::Vector3f>& cluster,
               double best) const {
    int visible = 0, hits = 0;
    const double floor = std::max(0.8 * best, inlier_fraction_);
    for (size_t k = 0; k < order_.size(); ++k) {
      if (static_cast<int>(k) == sample_ && (visible == 0 || static_cast<double>(hits) / visible < floor)) return 0;
      const int i = order_[k];
      const Eigen::Vector3f p = X * model_.points[i];
      if (viewpoint_ && (X.linear() * model_.normals[i]).dot(*viewpoint_ - p) <= 0) continue;
      ++visible;
      hits += pair.grid->Hit(p);
    }
    const double visible_fitness = visible ? static_cast<double>(hits) / visible : 0.0;
    if (visible_fitness < floor) return 0;
    const Eigen::Isometry3f X_inv = X.inverse();
    size_t covered = 0;
    for (const auto& q : cluster) covered += model_grid_.Hit(X_inv * q);
    return visible_fitness * static_cast<double>(covered) / cluster.size();
  }

 private:
  const OrientedCloud& model_;
  DilatedGrid model_grid_;
  std::optional<Eigen::Vector3f> viewpoint_;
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
                               const std::optional<Eigen::Vector3f>& viewpoint) const override {
    const size_t n = model.cloud.size();
    if (n < static_cast<size_t>(c.num_samples) || model.features.size() != n)
      return MakeError(ErrorCode::kInvalidArgument, "OPRANSAC: the PC-model has " + std::to_string(n) +
                                                        " described points, too few to align");
    if (clusters.empty()) return MakeError(ErrorCode::kInvalidArgument, "OPRANSAC: no cluster to align to");
    const int gamma_max = c.gamma0 + (c.gamma_steps - 1) * c.delta_gamma;
    const float radius = static_cast<float>(c.inlier_distance_m);

    // Correspondences once per model-cluster pair, reused across the gamma sweep.
    std::vector<PairData> pairs(clusters.size());
#pragma omp parallel for schedule(dynamic)
    for (int j = 0; j < static_cast<int>(clusters.size()); ++j) {
      const DescribedCloud& t = clusters[j];
      if (t.cloud.size() < static_cast<size_t>(c.num_samples)) continue;
      auto features = pcl::make_shared<pcl::PointCloud<pcl::FPFHSignature33>>();
      features->resize(t.features.size());
      for (size_t k = 0; k < t.features.size(); ++k)
        std::copy(t.features[k].begin(), t.features[k].end(), (*features)[k].histogram);
      pcl::KdTreeFLANN<pcl::FPFHSignature33> feature_tree;
      feature_tree.setInputCloud(features);
      const int k = std::min<int>(gamma_max, static_cast<int>(t.features.size()));
      pairs[j].nearest.resize(n);
      std::vector<float> d2;
      for (size_t i = 0; i < n; ++i) {
        pcl::FPFHSignature33 q;
        std::copy(model.features[i].begin(), model.features[i].end(), q.histogram);
        feature_tree.nearestKSearch(q, k, pairs[j].nearest[i], d2);
      }
      pairs[j].grid = std::make_unique<DilatedGrid>(t.cloud.points, radius);
      pairs[j].target = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      pairs[j].target->resize(t.cloud.size());
      for (size_t k2 = 0; k2 < t.cloud.size(); ++k2) (*pairs[j].target)[k2].getVector3fMap() = t.cloud.points[k2];
      pairs[j].tree.setInputCloud(pairs[j].target);
    }

    // The model's own k-d tree scores coverage: cluster points are moved into the model frame.
    auto model_points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    model_points->resize(n);
    for (size_t i = 0; i < n; ++i) (*model_points)[i].getVector3fMap() = model.cloud.points[i];
    pcl::KdTreeFLANN<pcl::PointXYZ> model_tree;
    model_tree.setInputCloud(model_points);

    const HypothesisScorer scorer(model.cloud, radius, viewpoint, c.inlier_fraction, c.seed);

    // Every (cluster, gamma) run is a task with its own stream.
    const int tasks = static_cast<int>(clusters.size()) * c.gamma_steps;
    std::vector<std::vector<ClusterAlignment>> runs(tasks);
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (const auto& p : model.cloud.points) centre += p / static_cast<float>(n);
#pragma omp parallel for schedule(dynamic)
    for (int task = 0; task < tasks; ++task) {
      const int j = task / c.gamma_steps, step = task % c.gamma_steps;
      PairData& pair = pairs[j];
      if (pair.nearest.empty()) continue;
      const int gamma = std::min<int>(c.gamma0 + step * c.delta_gamma, static_cast<int>(pair.nearest[0].size()));
      std::mt19937_64 rng(c.seed * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(task) * 0xbf58476d1ce4e5b9ull + 1);
      const auto& tp = clusters[j].cloud.points;
      const auto& sp = model.cloud.points;
      int since_best = 0;
      TopPoses top;
      for (int it = 0; it < c.max_iterations && since_best < kPatience; ++it, ++since_best) {
        int si[3], ti[3];
        for (int k = 0; k < 3; ++k) {
          si[k] = static_cast<int>(UnitFromBits(rng()) * n);
          const auto& cand = pair.nearest[si[k]];
          ti[k] = cand[static_cast<size_t>(UnitFromBits(rng()) * std::min<size_t>(gamma, cand.size()))];
        }
        if (si[0] == si[1] || si[0] == si[2] || si[1] == si[2]) continue;
        // Prerejection (as PCL's): the two triangles' edges must agree within the similarity.
        bool similar = true;
        for (int k = 0; k < 3 && similar; ++k) {
          const float ls = (sp[si[k]] - sp[si[(k + 1) % 3]]).norm(), lt = (tp[ti[k]] - tp[ti[(k + 1) % 3]]).norm();
          similar = std::min(ls, lt) >= c.similarity_threshold * std::max(ls, lt) && ls > 1e-4f;
        }
        if (!similar) continue;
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
        ClusterAlignment a = Evaluate(model, model_tree, clusters[j].cloud, pair, kept.second, radius, viewpoint);
        if (a.visible_fitness < c.inlier_fraction) continue;
        a.best_gamma = gamma;
        runs[task].push_back(a);
      }
    }

    // Reduce in index order (Algorithm 1, lines 18-21): per cluster the best score wins, the first
    // of equals; the next distinct poses are kept as its alternatives.
    std::vector<ClusterAlignment> per_cluster(clusters.size());
    for (size_t j = 0; j < clusters.size(); ++j) {
      std::vector<ClusterAlignment> all;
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
