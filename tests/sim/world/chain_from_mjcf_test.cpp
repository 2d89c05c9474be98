#include "sim/world/chain_from_mjcf.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "tests/build_paths.h"

namespace restock {
namespace {

const std::string kRoot = restock::testing::SourceDir();

struct ArmCase {
  std::string file, base;
  std::vector<std::string> frames;
};

void PrintTo(const ArmCase& a, std::ostream* os) { *os << a.file; }

using ModelPtr = std::unique_ptr<mjModel, void (*)(mjModel*)>;
ModelPtr Load(const std::string& path) {
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)), mj_deleteModel);
  EXPECT_TRUE(m) << path << ": " << error;
  return m;
}

// Our kinematics against MuJoCo's own (mj_kinematics, mj_jacSite) on the simulator's arm and on a
// second arm of other kinematics: the chain is read, not re-typed, so they agree to rounding.
class ChainFromMjcfTest : public ::testing::TestWithParam<ArmCase> {};

TEST_P(ChainFromMjcfTest, MatchesMuJoCoPosesAndJacobians) {
  const ArmCase& arm = GetParam();
  const ModelPtr m = Load(kRoot + "/" + arm.file);
  ASSERT_TRUE(m);
  const auto chain = ChainFromModel(m.get(), arm.base, arm.frames);
  ASSERT_TRUE(chain.ok()) << chain.error().message;
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  std::mt19937_64 rng(11);
  std::vector<double> jacp(3 * m->nv), jacr(3 * m->nv);
  for (int trial = 0; trial < 25; ++trial) {
    VecX q(chain.value().dof());
    for (int i = 0; i < q.size(); ++i) {
      const auto& j = chain.value().joints[i];
      std::uniform_real_distribution<double> u(std::max(j.lower, -3.0), std::min(j.upper, 3.0));
      q[i] = u(rng);
      d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, j.name.c_str())]] = q[i];
    }
    mj_kinematics(m.get(), d.get());
    mj_comPos(m.get(), d.get());
    for (size_t f = 0; f < arm.frames.size(); ++f) {
      const int site = mj_name2id(m.get(), mjOBJ_SITE, arm.frames[f].c_str());
      ASSERT_GE(site, 0);
      // MuJoCo's site poses are in its world frame; ours in the chain base's frame.
      const int base = mj_name2id(m.get(), mjOBJ_BODY, arm.base.c_str());
      Pose X_WB = Pose::Identity(), X_WS = Pose::Identity();
      X_WB.translation() = Vec3(d->xpos + 3 * base);
      X_WB.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * base);
      X_WS.translation() = Vec3(d->site_xpos + 3 * site);
      X_WS.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
      const Pose ours = ForwardKinematics(chain.value(), q, static_cast<int>(f));
      EXPECT_LT(((X_WB * ours).translation() - X_WS.translation()).norm(), 1e-9) << arm.frames[f];
      EXPECT_LT(((X_WB * ours).linear() - X_WS.linear()).norm(), 1e-9) << arm.frames[f];
      mj_jacSite(m.get(), d.get(), jacp.data(), jacr.data(), site);
      const Jacobian6 J = FrameJacobian(chain.value(), q, static_cast<int>(f));
      for (int i = 0; i < q.size(); ++i) {
        const int dof = m->jnt_dofadr[mj_name2id(m.get(), mjOBJ_JOINT, chain.value().joints[i].name.c_str())];
        const Vec3 v_W(jacp[dof], jacp[m->nv + dof], jacp[2 * m->nv + dof]);
        const Vec3 w_W(jacr[dof], jacr[m->nv + dof], jacr[2 * m->nv + dof]);
        EXPECT_LT((X_WB.linear() * J.col(i).head<3>() - v_W).norm(), 1e-9) << arm.frames[f] << " joint " << i;
        EXPECT_LT((X_WB.linear() * J.col(i).tail<3>() - w_W).norm(), 1e-9) << arm.frames[f] << " joint " << i;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Arms, ChainFromMjcfTest,
    ::testing::Values(ArmCase{"scenes/robot/sia5f.xml", "base_link", {"tcp", "tool0", "prox1", "prox2", "prox3", "prox4"}},
                      ArmCase{"tests/data/arm6.xml", "base", {"tool", "side"}}),
    [](const ::testing::TestParamInfo<ArmCase>& i) { return i.index == 0 ? std::string("sia5f") : std::string("arm6"); });

// The collision shapes, fixed to the chain joints once, follow the arm as MuJoCo's geoms do.
TEST(ChainFromMjcfTest, RobotGeometryFollowsMuJoCosGeoms) {
  const ModelPtr m = Load(kRoot + "/scenes/robot/sia5f.xml");
  ASSERT_TRUE(m);
  const auto chain = ChainFromModel(m.get(), "base_link", {"tcp"});
  ASSERT_TRUE(chain.ok());
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  mj_kinematics(m.get(), d.get());
  const auto geometry = RobotGeometryFromModel(m.get(), d.get(), chain.value(), VecX::Zero(7));
  ASSERT_TRUE(geometry.ok()) << geometry.error().message;
  // Base, seven links, gripper, two fingers, two pads: every collision geom of the arm.
  int collision_geoms = 0;
  for (int i = 0; i < m->ngeom; ++i) collision_geoms += m->geom_contype[i] != 0 || m->geom_conaffinity[i] != 0;
  EXPECT_EQ(static_cast<int>(geometry.value().shapes.size()), collision_geoms);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 10; ++trial) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = u(rng);
      d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, chain.value().joints[i].name.c_str())]] = q[i];
    }
    mj_kinematics(m.get(), d.get());
    const std::vector<Pose> X_BJ = JointPoses(chain.value(), q);
    for (const auto& s : geometry.value().shapes) {
      // Named geoms keep their name; unnamed ones are called <body>_geom<index>.
      int g = mj_name2id(m.get(), mjOBJ_GEOM, s.shape.name.c_str());
      const size_t at = s.shape.name.rfind("_geom");
      if (g < 0 && at != std::string::npos) g = std::stoi(s.shape.name.substr(at + 5));
      ASSERT_GE(g, 0) << s.shape.name;
      const Pose X = s.joint < 0 ? s.shape.X_FS : X_BJ[s.joint] * s.shape.X_FS;
      EXPECT_LT((X.translation() - Vec3(d->geom_xpos + 3 * g)).norm(), 1e-9) << s.shape.name;
      const Mat3 R_mj = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
      EXPECT_LT((X.linear() - R_mj).norm(), 1e-9) << s.shape.name;
    }
  }
}

TEST(ChainFromMjcfTest, ReadsLimitsAndSpeeds) {
  const auto chain = LoadChainFromMjcf(kRoot + "/scenes/robot/sia5f.xml", "base_link", {"tcp"});
  ASSERT_TRUE(chain.ok()) << chain.error().message;
  ASSERT_EQ(chain.value().dof(), 7);
  EXPECT_EQ(chain.value().joints[0].name, "S");
  EXPECT_NEAR(chain.value().joints[1].upper, 110 * M_PI / 180, 1e-9);  // degrees in the file
  EXPECT_NEAR(chain.value().joints[6].max_velocity, 6.1087, 1e-9);
}

TEST(ChainFromMjcfTest, BadRequestsAreNamed) {
  const std::string arm = kRoot + "/scenes/robot/sia5f.xml";
  auto no_frame = LoadChainFromMjcf(arm, "base_link", {"flange"});
  ASSERT_FALSE(no_frame.ok());
  EXPECT_NE(no_frame.error().message.find("'flange'"), std::string::npos);
  // The left pad hangs on a finger, not on the chain to the TCP.
  auto off_chain = LoadChainFromMjcf(arm, "base_link", {"tcp", "pad_left"});
  ASSERT_FALSE(off_chain.ok());
  EXPECT_NE(off_chain.error().message.find("'pad_left' is not on the chain"), std::string::npos);
  auto no_base = LoadChainFromMjcf(arm, "pedestal", {"tcp"});
  ASSERT_FALSE(no_base.ok());
  EXPECT_NE(no_base.error().message.find("'pedestal'"), std::string::npos);
  auto no_file = LoadChainFromMjcf(kRoot + "/tests/data/none.xml", "base", {"tool"});
  ASSERT_FALSE(no_file.ok());
  EXPECT_NE(no_file.error().message.find("none.xml"), std::string::npos);
}

}  // namespace
}  // namespace restock
