// libFuzzer target: a robot's MJCF through MuJoCo's compiler (from memory), then everything our
// code reads from the model it compiles: the size check before mjData is made, the arm's chain
// from the base body to its tool frames, and the links' collision geometry. Names are the SIA5F's
// (scenes/robot/sia5f.xml), so the seed reaches our code.
#include <mujoco/mujoco.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "sim/world/chain_from_mjcf.h"
#include "sim/world/model_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static std::unique_ptr<mjVFS> vfs = [] {
    auto v = std::make_unique<mjVFS>();
    mj_defaultVFS(v.get());
    return v;
  }();
  // An empty VFS file is a MuJoCo error (exit); on disk an empty MJCF is a parse error.
  if (size == 0 || mj_makeEmptyFileVFS(vfs.get(), "robot.xml", static_cast<int>(size)) != 0) return 0;
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "robot.xml")], data, size);
  char error[1000] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(mj_loadXML("robot.xml", vfs.get(), error, sizeof(error)), mj_deleteModel);
  mj_deleteFileVFS(vfs.get(), "robot.xml");
  if (!m || !restock::CheckModelSizes(m.get(), "robot.xml").ok()) return 0;
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  const auto chain = restock::ChainFromModel(m.get(), "base_link", {"tcp", "tool0", "prox1"});
  if (!chain.ok()) return 0;
  const restock::VecX q = restock::VecX::Zero(static_cast<int>(chain.value().dof()));
  mj_kinematics(m.get(), d.get());
  (void)restock::RobotGeometryFromModel(m.get(), d.get(), chain.value(), q);
  return 0;
}
