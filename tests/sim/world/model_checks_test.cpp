#include "sim/world/model_checks.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "sim/scenario/repository_root.h"
#include "sim/world/world_builder.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

namespace fs = std::filesystem;
const std::string kRobots = RepositoryRoot() + "/scenes/robot/";

using ModelPtr = std::unique_ptr<mjModel, void (*)(mjModel*)>;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A copy of the SIA5F robot (its description and MJCF) with `size_element` added to the MJCF.
std::string RobotWithSize(const std::string& name, const std::string& size_element) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("model_checks_" + name);
  fs::create_directories(dir);
  fs::copy_file(kRobots + "sia5f.yaml", dir / "sia5f.yaml", fs::copy_options::overwrite_existing);
  std::string xml = Slurp(kRobots + "sia5f.xml");
  const std::string open = "<mujoco model=\"sia5f\">";
  xml.replace(xml.find(open), open.size(), open + "\n  " + size_element);
  std::ofstream((dir / "sia5f.xml").string()) << xml;
  return (dir / "sia5f.yaml").string();
}

ModelPtr Compile(const std::string& path) {
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)), mj_deleteModel);
  EXPECT_TRUE(m) << error;
  return m;
}

// What mj_makeData really allocated: its buffer and its stack.
double AllocatedBytes(const mjModel* m) {
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  return static_cast<double>(d->nbuffer) + 8.0 * d->nstack;
}

// The bound holds for the world and for robots asking for more constraint rows, contacts and
// stack, and is not loose by more than the model-sized part it adds (4x the model's buffer + 1 MB).
TEST(ModelChecksTest, TheBoundIsAboveWhatMjMakeDataAllocates) {
  std::vector<ModelPtr> models;
  const auto world = testing::BuildWorld(testing::DefaultSceneWith("model_checks", ""));
  for (const char* size : {"<size njmax=\"100\"/>", "<size njmax=\"3000\" nconmax=\"2000\"/>",
                                  "<size nstack=\"3000000\" nuserdata=\"1000\"/>"})
    models.push_back(Compile(fs::path(RobotWithSize("bound", size)).replace_filename("sia5f.xml").string()));
  std::vector<const mjModel*> all = {world->model()};
  for (const auto& m : models) all.push_back(m.get());
  for (const mjModel* m : all) {
    const double bound = MjDataBytesBound(m), real = AllocatedBytes(m);
    std::cout << "[measured] njmax " << m->njmax << ", nstack " << m->nstack << ": allocated " << real / 1e6
              << " MB, bound " << bound / 1e6 << " MB\n";
    EXPECT_GE(bound, real);
    EXPECT_LE(bound, real + 4.0 * m->nbuffer + (2 << 20));
    EXPECT_TRUE(CheckModelSizes(m, "x.xml").ok());
  }
}

// A robot whose <size> asks for 6,000 constraint rows compiles (MuJoCo sizes its stack from them:
// about 1.9 GB of state in all) but is refused before the world's mj_makeData, naming the files
// and the size fields. (From about 13,000 rows MuJoCo's own compiler refuses: "could not create
// mjData".)
TEST(ModelChecksTest, ARobotAskingForHugeStateIsRefusedBeforeItIsAllocated) {
  const std::string robot = RobotWithSize("huge", "<size njmax=\"6000\"/>");
  const std::string mjcf = fs::path(robot).replace_filename("sia5f.xml").string();
  const ModelPtr m = Compile(mjcf);
  const Status s = CheckModelSizes(m.get(), mjcf);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(mjcf + ": the model's simulation state would take up to"), std::string::npos);
  EXPECT_NE(s.error().message.find("njmax 6000"), std::string::npos) << s.error().message;
  const std::string scenario = testing::DefaultSceneWith("huge_robot", "robot:\n  description: " + robot + "\n");
  try {
    testing::BuildWorld(scenario);
    ADD_FAILURE() << "the world was built";
  } catch (const RestockError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("(robot " + mjcf + ")"), std::string::npos) << what;
    EXPECT_NE(what.find("over the 1024 MB limit"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace restock
