// Helpers shared by the sim tests: build a world from a scenario file under tests/data/ or scenes/.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "sim/scenario/repository_root.h"
#include "sim/cell/mujoco_backend.h"
#include "sim/task/task_run.h"
#include "sim/world/world.h"
#include "tests/build_paths.h"

namespace restock::testing {

/// This checkout's scenes/default.yaml and assets/.
inline std::string DefaultScenePath() { return restock::testing::SourceDir() + "/scenes/default.yaml"; }
inline std::string AssetsPath() { return restock::testing::AssetsDir(); }

inline std::string DataFile(const std::string& name) {
  return restock::testing::SourceDir() + "/tests/data/" + name;
}

/// scenes/default.yaml with `extra_yaml` appended (new top-level blocks), as a temporary file.
inline std::string DefaultSceneWith(const std::string& name, const std::string& extra_yaml) {
  std::ifstream in(restock::testing::SourceDir() + "/scenes/default.yaml");
  const std::string path = ::testing::TempDir() + "/default_with_" + name + ".yaml";
  std::ofstream out(path);
  out << in.rdbuf() << "\n" << extra_yaml;
  return path;
}

/// The error LoadScenario gives for `path` ("no error" when it loads).
inline std::string ScenarioError(const std::string& path) {
  try {
    LoadScenario(path, DefaultWorldPaths().assets_dir);
  } catch (const RestockError& e) {
    return e.what();
  }
  return "no error";
}

inline std::unique_ptr<World> BuildWorld(const std::string& scenario_path, double settle_s = 0.0) {
  const WorldPaths paths = DefaultWorldPaths();
  auto w = World::Build(LoadScenario(scenario_path, paths.assets_dir), paths);
  if (settle_s > 0) w->Settle(settle_s);
  return w;
}

/// The task on the default scene for one tray product.
inline TaskRunOptions OneTarget(const std::string& label) {
  TaskRunOptions o;
  o.scenario = RepositoryRoot() + "/scenes/default.yaml";
  o.targets = {label};
  return o;
}

/// Streams 50 Hz set points at half the speed limits towards q, then holds q for `hold_s`.
inline void MoveArmTo(RobotBackend& backend, const std::vector<double>& q, double hold_s = 1.0) {
  std::vector<double> cur = backend.ReadJointState().value().position_rad;
  const double period = backend.Info().command_period_s;
  bool arrived = false;
  for (int k = 0; k < 2000 && !arrived; ++k) {
    arrived = true;
    for (size_t i = 0; i < q.size(); ++i) {
      const double step = backend.Info().joints[i].max_velocity_rad_s * period * 0.5;
      cur[i] += std::clamp(q[i] - cur[i], -step, step);
      arrived = arrived && cur[i] == q[i];
    }
    ASSERT_TRUE(backend.SendJointCommand({cur}).ok());
    ASSERT_TRUE(backend.WaitForNextCycle().ok());
  }
  for (int k = 0; k < static_cast<int>(hold_s / period); ++k) ASSERT_TRUE(backend.WaitForNextCycle().ok());
}

}  // namespace restock::testing
