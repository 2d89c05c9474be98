// JSON fields the verbs' records share.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

namespace restock {

/// A 4 x 4 transform as 16 numbers, row after row.
template <typename Scalar>
nlohmann::json RowMajorJson(const Eigen::Matrix<Scalar, 4, 4>& M) {
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(static_cast<double>(M(r, c)));
  return v;
}

}  // namespace restock
