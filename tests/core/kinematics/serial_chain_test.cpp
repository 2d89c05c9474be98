#include "core/kinematics/serial_chain.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace restock {
namespace {

Pose At(const Vec3& p, const Eigen::AngleAxisd& r = Eigen::AngleAxisd(0, Vec3::UnitZ())) {
  Pose X = Pose::Identity();
  X.translation() = p;
  X.linear() = r.toRotationMatrix();
  return X;
}

// A four-joint chain with skewed axes, a rotated offset and a prismatic joint, and a frame on
// the base, mid-chain and at the tip.
SerialChain TestChain() {
  SerialChain c;
  c.base = "base";
  auto joint = [&](const char* name, ChainJoint::Type t, const Pose& X, const Vec3& axis) {
    ChainJoint j;
    j.name = name;
    j.type = t;
    j.X_PJ = X;
    j.axis_J = axis.normalized();
    j.lower = -2;
    j.upper = 2;
    c.joints.push_back(j);
  };
  joint("a", ChainJoint::Type::kRevolute, At(Vec3(0, 0, 0.3)), Vec3::UnitZ());
  joint("b", ChainJoint::Type::kRevolute, At(Vec3(0.05, 0, 0.1), Eigen::AngleAxisd(0.4, Vec3::UnitX())), Vec3(0, 1, 0.2));
  joint("c", ChainJoint::Type::kPrismatic, At(Vec3(0.3, 0.02, 0)), Vec3(1, 0, 0.1));
  joint("d", ChainJoint::Type::kRevolute, At(Vec3(0.1, 0, 0), Eigen::AngleAxisd(-0.7, Vec3::UnitY())), Vec3::UnitX());
  c.frames = {{"on_base", -1, At(Vec3(0.1, 0.2, 0))}, {"mid", 1, At(Vec3(0, 0.05, 0.02))},
              {"tip", 3, At(Vec3(0.12, 0, 0.03), Eigen::AngleAxisd(0.3, Vec3::UnitZ()))}};
  return c;
}

// Rotation vector of R_b R_a^T: the small rotation taking a to b, in the base frame.
Vec3 RotationBetween(const Mat3& R_a, const Mat3& R_b) {
  const Eigen::AngleAxisd aa(R_b * R_a.transpose());
  return aa.angle() * aa.axis();
}

TEST(SerialChainTest, JacobianMatchesFiniteDifferences) {
  const SerialChain c = TestChain();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    VecX q(c.dof());
    for (int i = 0; i < c.dof(); ++i) q[i] = u(rng);
    for (int f = 0; f < static_cast<int>(c.frames.size()); ++f) {
      const Jacobian6 J = FrameJacobian(c, q, f);
      for (int i = 0; i < c.dof(); ++i) {
        VecX qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Pose Xp = ForwardKinematics(c, qp, f), Xm = ForwardKinematics(c, qm, f);
        const Vec3 v = (Xp.translation() - Xm.translation()) / (2 * h);
        const Vec3 w = RotationBetween(Xm.linear(), Xp.linear()) / (2 * h);
        // Central differences err by O(h^2) times the third derivative, ~1e-12 here; float-free.
        EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-7) << "frame " << f << " joint " << i;
        EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-7) << "frame " << f << " joint " << i;
      }
    }
  }
}

TEST(SerialChainTest, FramesBeforeAJointDoNotMoveWithIt) {
  const SerialChain c = TestChain();
  VecX q = VecX::Zero(c.dof());
  const Pose mid0 = ForwardKinematics(c, q, 1), base0 = ForwardKinematics(c, q, 0);
  q[2] = 0.5;
  q[3] = -1.0;
  EXPECT_TRUE(ForwardKinematics(c, q, 1).isApprox(mid0, 1e-12));
  EXPECT_TRUE(ForwardKinematics(c, q, 0).isApprox(base0, 1e-12));
  EXPECT_TRUE(FrameJacobian(c, q, 1).rightCols(2).isZero(0));
  // A prismatic joint moves the tip along its axis by exactly its travel, turning nothing.
  VecX q2 = q;
  q2[2] += 0.1;
  const Pose a = ForwardKinematics(c, q, 2), b = ForwardKinematics(c, q2, 2);
  EXPECT_NEAR((b.translation() - a.translation()).norm(), 0.1, 1e-12);
  EXPECT_TRUE(b.linear().isApprox(a.linear(), 1e-12));
}

TEST(SerialChainTest, BadArgumentsAreNamed) {
  const SerialChain c = TestChain();
  EXPECT_THROW(ForwardKinematics(c, VecX::Zero(3), 2), RestockError);
  VecX q = VecX::Zero(4);
  q[1] = std::nan("");
  EXPECT_THROW(FrameJacobian(c, q, 2), RestockError);
  EXPECT_THROW(ForwardKinematics(c, VecX::Zero(4), 7), RestockError);
  const auto missing = c.FrameIndex("flange");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("on_base, mid, tip"), std::string::npos);
  EXPECT_EQ(c.FrameIndex("tip").value(), 2);
  EXPECT_TRUE(c.WithinLimits(VecX::Constant(4, 1.9)));
  EXPECT_FALSE(c.WithinLimits(VecX::Constant(4, 2.1)));
  EXPECT_DOUBLE_EQ(c.Clamp(VecX::Constant(4, 3.0))[0], 2.0);
}

}  // namespace
}  // namespace restock
