#include "sim/scenario/robot_description.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "core/common/yaml_fields.h"
#include "sim/scenario/repository_root.h"

namespace restock {
namespace {

// A list of distinct, non-empty names of exactly `count` entries (0: at least one).
std::vector<std::string> Names(const Field& f, size_t count) {
  if (!f.IsSequence()) f.Fail("expected a list of names");
  const size_t n = f.Size();
  if ((count > 0 && n != count) || n == 0)
    f.Fail("expected " + (count > 0 ? std::to_string(count) : std::string("at least one")) + " names, got " +
           std::to_string(n));
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (size_t i = 0; i < n; ++i) {
    const std::string name = f.At(i).AsString();
    if (name.empty()) f.At(i).Fail("empty name");
    if (!seen.insert(name).second) f.At(i).Fail("'" + name + "' is listed twice");
    out.push_back(name);
  }
  return out;
}

template <size_t N>
std::array<std::string, N> NameArray(const Field& f) {
  const auto v = Names(f, N);
  std::array<std::string, N> out;
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

std::string Name(const Field& f) {
  const std::string s = f.AsString();
  if (s.empty()) f.Fail("empty name");
  return s;
}

}  // namespace

std::vector<std::string> RobotDescription::ChainFrames() const {
  std::vector<std::string> frames = {tcp_site, flange_site};
  frames.insert(frames.end(), proximity_sites.begin(), proximity_sites.end());
  return frames;
}

std::string DefaultRobotDescriptionFile() {
  return (std::filesystem::path(RepositoryRoot()) / "scenes" / "robot" / "sia5f.yaml").string();
}

RobotDescription LoadRobotDescription(const std::string& file) {
  const Field root = Field::Load(file);
  root.RequireKeysIn({"mjcf", "arm", "tool", "gripper"});
  RobotDescription r;
  r.file = file;
  const std::filesystem::path mjcf = std::filesystem::path(file).parent_path() / root["mjcf"].AsString();
  if (!std::filesystem::is_regular_file(mjcf)) root["mjcf"].Fail("no MJCF file '" + mjcf.string() + "'");
  r.mjcf = std::filesystem::absolute(mjcf).lexically_normal().string();

  const Field arm = root["arm"];
  arm.RequireKeysIn({"joints", "base_body", "ready_joints_rad", "self_collision_exclusion"});
  r.joints = Names(arm["joints"], 0);
  r.base_body = Name(arm["base_body"]);
  r.ready_joints_rad = arm["ready_joints_rad"].AsDoubles(r.dof());
  r.self_collision_exclusion = arm["self_collision_exclusion"].AsInt();
  if (r.self_collision_exclusion < 0 || r.self_collision_exclusion >= static_cast<int>(r.dof()))
    arm["self_collision_exclusion"].Fail("must be in [0, " + std::to_string(r.dof() - 1) + "] for " +
                                         std::to_string(r.dof()) + " joints, got " +
                                         arm["self_collision_exclusion"].ValueText());

  const Field tool = root["tool"];
  tool.RequireKeysIn({"tcp_site", "flange_site", "proximity_sites"});
  r.tcp_site = Name(tool["tcp_site"]);
  r.flange_site = Name(tool["flange_site"]);
  r.proximity_sites = NameArray<4>(tool["proximity_sites"]);

  const Field gripper = root["gripper"];
  gripper.RequireKeysIn({"body", "finger_joints", "pad_geoms", "pad_sites"});
  r.gripper_body = Name(gripper["body"]);
  r.finger_joints = NameArray<2>(gripper["finger_joints"]);
  r.pad_geoms = NameArray<2>(gripper["pad_geoms"]);
  r.pad_sites = NameArray<2>(gripper["pad_sites"]);
  return r;
}

}  // namespace restock
