// Scenario + catalogs + robot description -> one MJCF document. The only place that knows how a
// restock scene is spelled in MuJoCo's XML.
#pragma once

#include <string>

#include "sim/scenario/scenario.h"

namespace restock {

/// Where the builder finds the assets (the robot's MJCF comes from the scenario's description).
struct WorldPaths {
  std::string assets_dir;  // assets/
};

/// Body name of a placed product instance in the MJCF ("product:" + instance).
std::string ProductBodyName(const std::string& instance);

/// Name of the mocap body a camera is mounted on.
std::string CameraMountName(const std::string& camera);

/// The MJCF of the whole scene, with file references relative to `model_dir`, the folder the XML
/// will be loaded from (MuJoCo 2.2.2 prefixes even absolute include paths with it). Requires
/// PlaceProducts to have run. Throws RestockError naming the file when a product's mesh is missing.
std::string BuildWorldXml(const Scenario& scenario, const FixtureLayout& layout,
                          const WorldPaths& paths, const std::string& model_dir);

}  // namespace restock
