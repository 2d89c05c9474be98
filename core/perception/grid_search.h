// Exact nearest-neighbour and radius search on a uniform grid, as a PCL search method.
//
// Why: FLANN (behind pcl::KdTreeFLANN and pcl::search::KdTree) opens an OpenMP parallel region
// for every single query; the filters, features and ICP ask one query at a time, so most of their
// time went to thread wake-ups (futex system calls), not to searching. 3-D clouds of objects and
// trays are small and evenly dense, where a grid answers the same queries exactly.
//
// It derives from pcl::search::KdTree so it plugs into every PCL stage that takes a search method
// (NormalEstimation, EuclideanClusterExtraction, MovingLeastSquares, FPFH, ICP). Include only from
// PCL translation units.
#pragma once

#include <pcl/search/kdtree.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace restock {

template <typename PointT>
class GridSearch final : public pcl::search::KdTree<PointT> {
 public:
  using Base = pcl::search::KdTree<PointT>;
  using typename Base::PointCloudConstPtr;
  using IndicesConstPtr = pcl::IndicesConstPtr;
  using Ptr = pcl::shared_ptr<GridSearch<PointT>>;

  /// `cell_m`: the grid's cell edge; about the typical search radius (any value is exact).
  explicit GridSearch(float cell_m) : Base(true), cell_(cell_m) { this->name_ = "GridSearch"; }

  void setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices = IndicesConstPtr()) override {
    this->input_ = cloud;
    this->indices_ = indices;
    Build();
  }

  int nearestKSearch(const PointT& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    k_indices.clear();
    k_sqr_distances.clear();
    if (k <= 0 || order_.empty() || !Finite(point)) return 0;
    const Eigen::Vector3f q = point.getVector3fMap();
    const Eigen::Vector3i c = CellOf(q);
    // Rings of cells at growing Chebyshev distance; a point beyond ring R is at least R cells away.
    std::vector<std::pair<float, int>> best;  // max-heap on distance, at most k
    const int first = std::max({0, -c.x(), -c.y(), -c.z(), c.x() - dims_.x() + 1, c.y() - dims_.y() + 1,
                                c.z() - dims_.z() + 1});
    const int last = std::max({c.x(), c.y(), c.z(), dims_.x() - 1 - c.x(), dims_.y() - 1 - c.y(),
                               dims_.z() - 1 - c.z()});
    for (int ring = first; ring <= last; ++ring) {
      VisitRing(c, ring, [&](int index, float d2) {
        if (static_cast<int>(best.size()) < k) {
          best.emplace_back(d2, index);
          std::push_heap(best.begin(), best.end());
        } else if (std::make_pair(d2, index) < best.front()) {
          std::pop_heap(best.begin(), best.end());
          best.back() = {d2, index};
          std::push_heap(best.begin(), best.end());
        }
      }, q);
      const float reach = ring * cell_used_;
      if (static_cast<int>(best.size()) == k && best.front().first <= reach * reach) break;
    }
    std::sort_heap(best.begin(), best.end());
    for (const auto& [d2, i] : best) {
      k_indices.push_back(i);
      k_sqr_distances.push_back(d2);
    }
    return static_cast<int>(k_indices.size());
  }

  int radiusSearch(const PointT& point, double radius, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override {
    k_indices.clear();
    k_sqr_distances.clear();
    if (order_.empty() || !Finite(point) || !(radius >= 0)) return 0;
    const Eigen::Vector3f q = point.getVector3fMap();
    const float r2 = static_cast<float>(radius * radius);
    std::vector<std::pair<float, int>> found;
    VisitBox(q, static_cast<float>(radius), [&](int index, float d2) {
      if (d2 <= r2) found.emplace_back(d2, index);
    });
    if (this->sorted_results_ || (max_nn > 0 && found.size() > max_nn)) std::sort(found.begin(), found.end());
    if (max_nn > 0 && found.size() > max_nn) found.resize(max_nn);
    for (const auto& [d2, i] : found) {
      k_indices.push_back(i);
      k_sqr_distances.push_back(d2);
    }
    return static_cast<int>(k_indices.size());
  }

  /// The nearest point within `max_distance` of `q`: false when there is none.
  bool Nearest(const Eigen::Vector3f& q, float max_distance, int& index, float& sqr_distance) const {
    index = -1;
    sqr_distance = max_distance * max_distance;
    if (order_.empty() || !q.allFinite()) return false;
    VisitBox(q, max_distance, [&](int i, float d2) {
      if (d2 < sqr_distance || (d2 == sqr_distance && index < 0)) {
        sqr_distance = d2;
        index = i;
      }
    });
    return index >= 0;
  }

 private:
  static bool Finite(const PointT& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

  void Build() {
    order_.clear();
    starts_.clear();
    const auto& cloud = *this->input_;
    std::vector<int> candidates;
    if (this->indices_) candidates = *this->indices_;
    else
      for (int i = 0; i < static_cast<int>(cloud.size()); ++i) candidates.push_back(i);
    Eigen::AlignedBox3f box;
    std::vector<int> finite;
    for (int i : candidates)
      if (Finite(cloud[i])) {
        finite.push_back(i);
        box.extend(cloud[i].getVector3fMap());
      }
    if (finite.empty()) return;
    // Coarser cells when the cloud is large: still exact, and the table stays under 16M cells.
    cell_used_ = cell_;
    const Eigen::Vector3f extent = box.sizes();
    while ((extent / cell_used_).array().floor().cwiseMax(0).matrix().prod() > 16e6f) cell_used_ *= 2;
    origin_ = box.min();
    dims_ = ((extent / cell_used_).array().floor().cast<int>() + 1).matrix();
    // Counting sort of the points by cell: cell k holds order_[starts_[k] .. starts_[k + 1]).
    const size_t cells = static_cast<size_t>(dims_.x()) * dims_.y() * dims_.z();
    starts_.assign(cells + 1, 0);
    std::vector<uint32_t> cell_of(finite.size());
    for (size_t k = 0; k < finite.size(); ++k) {
      cell_of[k] = static_cast<uint32_t>(Flat(ClampCell(CellOf(cloud[finite[k]].getVector3fMap()))));
      ++starts_[cell_of[k] + 1];
    }
    for (size_t k = 0; k < cells; ++k) starts_[k + 1] += starts_[k];
    order_.resize(finite.size());
    std::vector<uint32_t> fill(starts_.begin(), starts_.end() - 1);
    for (size_t k = 0; k < finite.size(); ++k) order_[fill[cell_of[k]]++] = finite[k];
    points_.resize(order_.size());
    for (size_t k = 0; k < order_.size(); ++k) points_[k] = cloud[order_[k]].getVector3fMap();
  }

  Eigen::Vector3i CellOf(const Eigen::Vector3f& p) const {
    return ((p - origin_) / cell_used_).array().floor().template cast<int>();
  }
  Eigen::Vector3i ClampCell(const Eigen::Vector3i& c) const {
    return c.cwiseMax(0).cwiseMin((dims_.array() - 1).matrix());
  }
  size_t Flat(const Eigen::Vector3i& c) const {
    return (static_cast<size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }

  template <typename Visit>
  void VisitCell(const Eigen::Vector3i& c, const Eigen::Vector3f& q, Visit&& visit) const {
    const size_t f = Flat(c);
    for (uint32_t k = starts_[f]; k < starts_[f + 1]; ++k) visit(order_[k], (points_[k] - q).squaredNorm());
  }

  // Every point in the cells that a ball of `radius` around q can touch.
  template <typename Visit>
  void VisitBox(const Eigen::Vector3f& q, float radius, Visit&& visit) const {
    const Eigen::Vector3i lo = ClampCell(CellOf(q - Eigen::Vector3f::Constant(radius)));
    const Eigen::Vector3i hi = ClampCell(CellOf(q + Eigen::Vector3f::Constant(radius)));
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) VisitCell(Eigen::Vector3i(x, y, z), q, visit);
  }

  // Every point in the cells at Chebyshev distance `ring` from cell c (inside the grid).
  template <typename Visit>
  void VisitRing(const Eigen::Vector3i& c, int ring, Visit&& visit, const Eigen::Vector3f& q) const {
    const Eigen::Vector3i lo = (c.array() - ring).max(0).matrix();
    const Eigen::Vector3i hi = (c.array() + ring).min(dims_.array() - 1).matrix();
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const bool face = std::abs(z - c.z()) == ring || std::abs(y - c.y()) == ring;
        for (int x = lo.x(); x <= hi.x(); ++x) {
          if (!face && std::abs(x - c.x()) != ring) {
            // Interior of the ring's box: jump to its far side.
            if (x < c.x() + ring) x = std::max(x, c.x() + ring - 1);
            continue;
          }
          VisitCell(Eigen::Vector3i(x, y, z), q, visit);
        }
      }
  }

  float cell_;
  float cell_used_ = 0;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<uint32_t> starts_;         // (cells + 1) offsets into order_
  std::vector<int> order_;               // point indices, grouped by cell
  std::vector<Eigen::Vector3f> points_;  // their coordinates, in the same order
};

/// A shared GridSearch with the given cell, for PCL's setSearchMethod.
template <typename PointT>
typename GridSearch<PointT>::Ptr MakeGridSearch(float cell_m) {
  return pcl::make_shared<GridSearch<PointT>>(cell_m);
}

}  // namespace restock
