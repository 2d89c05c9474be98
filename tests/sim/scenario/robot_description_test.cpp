#include "sim/scenario/robot_description.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>

#include "sim/scenario/repository_root.h"
#include "sim/task/planning_scene.h"
#include "sim/sensors/renderer.h"
#include "sim/world/world.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

const std::string kRobots = RepositoryRoot() + "/scenes/robot/";

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

using Edits = std::vector<std::pair<std::string, std::string>>;

// sia5f.yaml with each edit's first text replaced by its second, written to a temporary folder
// with a copy of sia5f.xml (so its relative MJCF path still resolves).
std::string EditedDescription(const std::string& name, const Edits& edits) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("robot_" + name);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kRobots + "sia5f.xml", dir / "sia5f.xml", std::filesystem::copy_options::overwrite_existing);
  std::string text = Slurp(kRobots + "sia5f.yaml");
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::string path = (dir / "sia5f.yaml").string();
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& path) {
  try {
    LoadRobotDescription(path);
  } catch (const RestockError& e) {
    return e.what();
  }
  return "no error";
}

// The world's error for the default scene on a robot description ("no error" when it builds).
std::string BuildError(const std::string& description) {
  const std::string scenario = testing::DefaultSceneWith("robot", "robot:\n  description: " + description + "\n");
  try {
    testing::BuildWorld(scenario);
  } catch (const RestockError& e) {
    return e.what();
  }
  return "no error";
}

// An edited description and a part of the error it must give.
struct ErrorCase {
  Edits edits;
  std::string message;
};

// Every case's error, from `error_of` its description file, names that file and the case's part.
void ExpectEachNamed(const std::string& name, const std::vector<ErrorCase>& cases,
                     const std::function<std::string(const std::string&)>& error_of) {
  for (const ErrorCase& c : cases) {
    const std::string path = EditedDescription(name, c.edits);
    const std::string e = error_of(path);
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
  }
}

TEST(RobotDescriptionTest, TheSia5fIsDescribedByItsFile) {
  const RobotDescription r = LoadRobotDescription(DefaultRobotDescriptionFile());
  EXPECT_EQ(r.dof(), 7u);
  EXPECT_EQ(r.joints.front(), "S");
  EXPECT_EQ(r.joints.back(), "T");
  EXPECT_TRUE(std::filesystem::path(r.mjcf).is_absolute());
  EXPECT_TRUE(std::filesystem::is_regular_file(r.mjcf));
  EXPECT_EQ(r.ready_joints_rad.size(), 7u);
  EXPECT_EQ(r.self_collision_exclusion, 3);
  const std::vector<std::string> frames = {"tcp", "tool0", "prox1", "prox2", "prox3", "prox4"};
  EXPECT_EQ(r.ChainFrames(), frames);  // the TCP first: the planner's frame 0
}

TEST(RobotDescriptionTest, FileErrorsNameTheFileAndTheField) {
  ExpectEachNamed("file_error", {
      {{{"mjcf: sia5f.xml", "mjcf: nowhere.xml"}}, "field 'mjcf'"},
      {{{"  base_body: base_link\n", ""}}, "field 'arm.base_body'"},
      {{{"[prox1, prox2, prox3, prox4]", "[prox1, prox2, prox3]"}}, "field 'tool.proximity_sites'"},
      {{{"[S, L, E, U, R, B, T]", "[S, L, E, U, R, B, B]"}}, "listed twice"},
      {{{"[0, 0, 0, 0, 0, -1.2, 0]", "[0, 0, 0, -1.2, 0]"}}, "field 'arm.ready_joints_rad'"},
      {{{"self_collision_exclusion: 3", "self_collision_exclusion: 7"}}, "field 'arm.self_collision_exclusion'"},
      {{{"  body: gripper\n", "  body: gripper\n  fingers: 2\n"}}, "fingers"},
  }, LoadError);
}

TEST(RobotDescriptionTest, NamesTheModelLacksAreNamedWithTheirField) {
  ExpectEachNamed("model_error", {
      {{{"[S, L, E, U, R, B, T]", "[S, L, X, U, R, B, T]"}}, "arm.joints[2]: the model has no joint named 'X'"},
      {{{"[S, L, E, U, R, B, T]", "[S, L, E, U, R, T, B]"}}, "arm.joints: [S, L, E, U, R, T, B], but the chain"},
      {{{"[S, L, E, U, R, B, T]", "[S, L, E, U, R, B]"}, {"[0, 0, 0, 0, 0, -1.2, 0]", "[0, 0, 0, 0, 0, -1.2]"}}, "but the chain from 'base_link' to 'tcp' has [S, L, E, U, R, B, T]"},
      {{{"[finger_left, finger_right]", "[finger_left, T]"}}, "gripper.finger_joints[1]: joint 'T' is not a slide joint"},
      {{{"tcp_site: tcp", "tcp_site: tool"}}, "tool.tcp_site: the model has no site named 'tool'"},
      {{{"[pad_left, pad_right]\n  pad_sites", "[pad_left, pads]\n  pad_sites"}}, "gripper.pad_geoms[1]"},
      {{{"base_body: base_link", "base_body: base"}}, "arm.base_body: the model has no body named 'base'"},
  }, BuildError);
  EXPECT_EQ(BuildError(kRobots + "sia5f.yaml"), "no error");
}

// Speed limits for fewer joints than the arm has would be read past their end: refused, named.
TEST(RobotDescriptionTest, SpeedLimitsMustCoverEveryArmJoint) {
  const std::string path = EditedDescription("speeds", {});
  const std::string xml_path = (std::filesystem::path(path).parent_path() / "sia5f.xml").string();
  std::string xml = Slurp(xml_path);
  const std::string full = "data=\"3.4907 3.4907 3.4907 3.4907 3.4907 4.0143 6.1087\"";
  ASSERT_NE(xml.find(full), std::string::npos);
  xml.replace(xml.find(full), full.size(), "data=\"3.4907 3.4907 3.4907 3.4907 3.4907 4.0143\"");
  std::ofstream(xml_path) << xml;
  const std::string e = BuildError(path);
  EXPECT_NE(e.find(path + ": the MJCF's numeric 'max_velocity' has 6 values for 7 arm joints"), std::string::npos) << e;
}

TEST(RobotDescriptionTest, AScenarioNamesItsRobotAndOneStartAnglePerJoint) {
  const std::string six = "robot:\n  description: " + kRobots + "six_axis.yaml\n";
  EXPECT_NE(testing::ScenarioError(testing::DefaultSceneWith("nofile", "robot:\n  description: robot/none.yaml\n"))
                .find("field 'robot.description': no robot description file"),
            std::string::npos);
  const std::string seven = testing::ScenarioError(
      testing::DefaultSceneWith("seven", six + "  initial_joints_deg: [0, 10, 90, 140, 80, 70, 0]\n"));
  EXPECT_NE(seven.find("field 'robot.initial_joints_deg': expected 6 joint angles"), std::string::npos) << seven;
  const Scenario s = LoadScenario(testing::DefaultSceneWith("six", six + "  initial_joints_deg: [0, 10, 90, 140, 80, 70]\n"),
                                  DefaultWorldPaths().assets_dir);
  EXPECT_EQ(s.robot.dof(), 6u);
  ASSERT_EQ(s.initial_joints_rad.size(), 6u);
  EXPECT_DOUBLE_EQ(s.initial_joints_rad[4], 80 * M_PI / 180);
}

// The six-axis arm of scenes/six_axis.yaml: its own names throughout, found by the description.
TEST(RobotDescriptionTest, TheSixAxisArmIsBuiltSeenAndPlannedFor) {
  auto world = testing::BuildWorld(RepositoryRoot() + "/scenes/six_axis.yaml");
  const mjModel* m = world->model();
  EXPECT_EQ(world->ids().arm_qpos.size(), 6u);
  EXPECT_STREQ(mj_id2name(m, mjOBJ_SITE, world->ids().proximity_site[3]), "range_right");
  const SerialChain chain = ArmChain(*world).value();
  ASSERT_EQ(chain.dof(), 6);
  EXPECT_EQ(chain.frames[0].name, "six_tcp");
  // Its ready pose puts the TCP where the SIA5F's ready pose does: the IK's solution rounded to
  // 1 mrad per joint, which moves a TCP at most 6 x 0.5 mrad x 1 m (its reach) away.
  auto sia = testing::BuildWorld(RepositoryRoot() + "/scenes/default.yaml");
  const Pose X_six = ForwardKinematics(chain, ArmJoints(*world), 0);
  const Pose X_sia = ForwardKinematics(ArmChain(*sia).value(), ArmJoints(*sia), 0);
  EXPECT_LT((X_six.translation() - X_sia.translation()).norm(), 6 * 0.0005 * 1.0);
  EXPECT_LT(Eigen::AngleAxisd(X_six.linear().transpose() * X_sia.linear()).angle(), 6 * 0.0005);
  // The planner's collision world: ready is free, and the self-collision exclusion is the file's.
  CollisionWorld collision = SceneCollisionWorld(*world).value();
  EXPECT_FALSE(collision.Check(ArmJoints(*world)).colliding);
  EXPECT_EQ(ArmGeometry(*world, chain).value().self_exclusion, 2);
  // Upper arm level and the elbow folded shut (163 deg) bring the forearm (joint 3) down onto the
  // base (the chain's base, -1), more than two joints apart, so the planner checks the pair.
  VecX folded = VecX::Zero(6);
  folded[1] = M_PI / 2;
  folded[2] = 2.85;
  const CollisionReport fold = collision.Check(folded);
  EXPECT_TRUE(fold.colliding);
  std::cout << "[measured] folded: " << fold.robot_part << " / " << fold.other << "\n";
  // The workspace camera sees every link of the arm.
  GlContext gl;
  Renderer renderer(gl, *world);
  const SegmentationImage seg = renderer.RenderSegmentation(1);
  std::set<std::string> seen;
  for (int body : seg.body)
    if (body > 0) seen.insert(mj_id2name(m, mjOBJ_BODY, body));
  for (const char* link : {"shoulder", "upper_arm", "forearm", "six_gripper"}) EXPECT_TRUE(seen.count(link)) << link;
}

}  // namespace
}  // namespace restock
