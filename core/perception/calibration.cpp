#include "core/perception/calibration.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "core/geometry/mesh.h"

namespace restock {
namespace {

struct Plane {
  Vec3 n = Vec3::UnitZ();  // unit normal
  double d = 0;            // n.p + d = 0
  std::vector<size_t> inliers;
};

// Least-squares plane through the points picked by `idx`.
Plane FitPlane(const std::vector<Vec3>& pts, const std::vector<size_t>& idx) {
  Vec3 mean = Vec3::Zero();
  for (size_t i : idx) mean += pts[i];
  mean /= static_cast<double>(idx.size());
  Mat3 cov = Mat3::Zero();
  for (size_t i : idx) cov += (pts[i] - mean) * (pts[i] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  Plane p;
  p.n = eig.eigenvectors().col(0);
  p.d = -p.n.dot(mean);
  p.inliers = idx;
  return p;
}

// RANSAC for the largest plane among the still unused points, then a least-squares refit.
Plane LargestPlane(const std::vector<Vec3>& pts, const std::vector<char>& used, const CalibrationConfig& c,
                   std::mt19937_64& rng) {
  std::vector<size_t> free;
  for (size_t i = 0; i < pts.size(); ++i)
    if (!used[i]) free.push_back(i);
  Plane best;
  if (free.size() < 3) return best;
  for (int it = 0; it < c.ransac_iterations; ++it) {
    const size_t a = free[static_cast<size_t>(UnitFromBits(rng()) * free.size())];
    const size_t b = free[static_cast<size_t>(UnitFromBits(rng()) * free.size())];
    const size_t e = free[static_cast<size_t>(UnitFromBits(rng()) * free.size())];
    const Vec3 n = (pts[b] - pts[a]).cross(pts[e] - pts[a]);
    if (n.norm() < 1e-9) continue;
    const Vec3 u = n.normalized();
    const double d = -u.dot(pts[a]);
    std::vector<size_t> in;
    for (size_t i : free)
      if (std::fabs(u.dot(pts[i]) + d) < c.plane_inlier_m) in.push_back(i);
    if (in.size() > best.inliers.size()) best = Plane{u, d, std::move(in)};
  }
  if (best.inliers.size() >= 3) {
    // Refit on the inliers, then gather them again around the refined plane.
    Plane refit = FitPlane(pts, best.inliers);
    std::vector<size_t> in;
    for (size_t i : free)
      if (std::fabs(refit.n.dot(pts[i]) + refit.d) < c.plane_inlier_m) in.push_back(i);
    best = FitPlane(pts, in);
  }
  return best;
}

// Turns the plane's normal towards the camera (the origin): that is a seen face's outward side.
// Returns its inliers' centroid.
Vec3 FaceTheCamera(Plane& p, const std::vector<Vec3>& pts) {
  Vec3 centroid = Vec3::Zero();
  for (size_t i : p.inliers) centroid += pts[i];
  centroid /= static_cast<double>(p.inliers.size());
  if (p.n.dot(-centroid) < 0) { p.n = -p.n; p.d = -p.d; }
  return centroid;
}

// A plane seen in the camera frame and the box plane it is: n_C . corner_C = offset for the box's
// top corner, n_C = R_CO n_O; weighted by its points.
struct FaceFit {
  Vec3 n_C, n_O;
  double offset = 0;
  double weight = 1;
};

// The box pose from its fitted planes: rotation from the normal pairs, each weighted by its points
// (Kabsch), translation from the corner they meet at (least squares when more than three).
Pose SolveBoxPose(const std::vector<FaceFit>& faces, const Vec3& corner_O) {
  Mat3 H = Mat3::Zero();
  Eigen::MatrixXd A(faces.size(), 3);
  Eigen::VectorXd rhs(faces.size());
  for (size_t k = 0; k < faces.size(); ++k) {
    H += faces[k].weight * faces[k].n_C * faces[k].n_O.transpose();
    A.row(static_cast<Eigen::Index>(k)) = faces[k].n_C.transpose();
    rhs[static_cast<Eigen::Index>(k)] = faces[k].offset;
  }
  Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 R_OC = svd.matrixV() * svd.matrixU().transpose();
  if (R_OC.determinant() < 0) {
    Mat3 V = svd.matrixV();
    V.col(2) *= -1;
    R_OC = V * svd.matrixU().transpose();
  }
  const Vec3 corner_C = A.colPivHouseholderQr().solve(rhs);
  Pose X_OC = Pose::Identity();
  X_OC.linear() = R_OC;
  X_OC.translation() = corner_O - R_OC * corner_C;
  return X_OC;
}

// The deck around the box by the pose estimate X_OC: points outside the box's footprint and crop
// margin, within deck_radius_m of its base centre and deck_band_m of its base height; its normal
// is the box's up and the top corner stands box.size.z() above it. None when off or too few points
// lie on one plane facing up.
std::optional<FaceFit> FitDeck(const PointCloud& cloud_C, const Pose& X_OC, const ReferenceBox& box,
                               const CalibrationConfig& c, std::mt19937_64& rng) {
  if (!(c.deck_radius_m > 0)) return std::nullopt;
  const Vec3 half = box.size / 2 + Vec3::Constant(c.crop_margin_m);
  std::vector<Vec3> pts;
  for (const auto& p : cloud_C.points) {
    if (!p.allFinite()) continue;
    const Vec3 q = X_OC * p.cast<double>();
    const bool under_box = std::fabs(q.x()) < half.x() && std::fabs(q.y()) < half.y();
    if (!under_box && std::fabs(q.z()) < c.deck_band_m && q.head<2>().norm() < c.deck_radius_m)
      pts.push_back(p.cast<double>());
  }
  Plane deck = LargestPlane(pts, std::vector<char>(pts.size(), 0), c, rng);
  if (deck.inliers.size() < static_cast<size_t>(10 * c.min_face_points)) return std::nullopt;
  FaceTheCamera(deck, pts);
  if ((X_OC.linear() * deck.n).z() < std::cos(10 * M_PI / 180)) return std::nullopt;  // not the deck
  return FaceFit{deck.n, Vec3::UnitZ(), box.size.z() - deck.d, static_cast<double>(deck.inliers.size())};
}

}  // namespace

Expected<Calibration> CalibrateCamera(const PointCloud& cloud_C, const ReferenceBox& box, const Pose& X_BC0,
                                      const CalibrationConfig& c) {
  if (!(box.size.minCoeff() > 0))
    return MakeError(ErrorCode::kInvalidArgument, "calibration: the reference box needs positive extents");
  // Keep the points that, by the nominal pose, lie in the box's neighbourhood above its base.
  const Pose X_OC0 = box.X_BO.inverse() * X_BC0;
  const Vec3 half = box.size / 2 + Vec3::Constant(c.crop_margin_m);
  std::vector<Vec3> pts;
  for (const auto& p : cloud_C.points) {
    if (!p.allFinite()) continue;
    const Vec3 q = X_OC0 * p.cast<double>();
    if (std::fabs(q.x()) < half.x() && std::fabs(q.y()) < half.y() && q.z() > 0.004 && q.z() < box.size.z() + c.crop_margin_m)
      pts.push_back(p.cast<double>());
  }
  if (pts.size() < static_cast<size_t>(3 * c.min_face_points))
    return MakeError(ErrorCode::kNotFound, "calibration: only " + std::to_string(pts.size()) +
                                               " points near the reference box's expected place");
  // Fit faces; name each by the box axis its normal is closest to (through the nominal pose).
  std::mt19937_64 rng(c.seed);
  std::vector<char> used(pts.size(), 0);
  const Mat3 R_OC0 = X_OC0.linear();
  std::vector<FaceFit> faces_seen;
  Vec3 corner_O = Vec3::Zero();
  int faces = 0;
  bool have_axis[3] = {false, false, false};
  for (int attempt = 0; attempt < 10 && faces < 3; ++attempt) {
    Plane p = LargestPlane(pts, used, c, rng);
    if (p.inliers.size() < static_cast<size_t>(c.min_face_points)) break;
    for (size_t i : p.inliers) used[i] = 1;
    const Vec3 centroid = FaceTheCamera(p, pts);
    const Vec3 n_O = R_OC0 * p.n;
    int axis;
    n_O.cwiseAbs().maxCoeff(&axis);
    if (have_axis[axis] || std::fabs(n_O[axis]) < std::cos(30 * M_PI / 180)) continue;  // not a new box face
    if (axis == 2 && n_O.z() < 0) continue;  // the bottom cannot be seen
    // An upward plane low down is the support the box stands on, not its top.
    if (axis == 2 && (X_OC0 * centroid).z() < box.size.z() / 2) continue;
    have_axis[axis] = true;
    const double sign = n_O[axis] > 0 ? 1.0 : -1.0;
    Vec3 face_normal_O = Vec3::Zero();
    face_normal_O[axis] = sign;
    corner_O[axis] = axis == 2 ? box.size.z() : sign * box.size[axis] / 2;
    faces_seen.push_back({p.n, face_normal_O, -p.d, static_cast<double>(p.inliers.size())});
    ++faces;
  }
  if (faces < 3)
    return MakeError(ErrorCode::kNotFound, "calibration: found " + std::to_string(faces) +
                                               " of the three box faces needed (top and two sides)");
  Pose X_OC = SolveBoxPose(faces_seen, corner_O);
  // With the faces' estimate (a few mm and tenths of a degree off) the deck is found in a narrow
  // band, and the pose is solved again with it.
  const std::optional<FaceFit> deck = FitDeck(cloud_C, X_OC, box, c, rng);
  if (deck) {
    faces_seen.push_back(*deck);
    X_OC = SolveBoxPose(faces_seen, corner_O);
  }
  Calibration out;
  out.X_BC = box.X_BO * X_OC;
  out.faces_used = faces;
  out.deck_used = deck.has_value();
  return out;
}

}  // namespace restock
