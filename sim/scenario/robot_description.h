// The robot a scenario names: its MJCF and which of the MJCF's joints, bodies, sites and geoms are
// the arm, the base, the TCP, the proximity sensors and the gripper. Everything in sim/ reads the
// robot from here, so a second arm needs a description, not code (docs/world.md, "Robots").
#pragma once

#include <array>
#include <string>
#include <vector>

namespace restock {

/// A robot description file (scenes/robot/*.yaml), with its paths made absolute. Plain data; the
/// names are checked against the compiled model when the world is built.
struct RobotDescription {
  std::string file;  // the description YAML it came from
  std::string mjcf;  // the robot's MJCF, absolute
  // The arm, base to tip: each joint is a hinge driven by a position servo of the same name.
  std::vector<std::string> joints;
  std::string base_body;
  std::vector<double> ready_joints_rad;  // start configuration when a scenario gives none
  int self_collision_exclusion = 0;      // links up to this many joints apart overlap by design
  // The tool: the TCP and flange sites and the four proximity sensors (paper Figure 19; a sensor
  // looks along its site's +z).
  std::string tcp_site, flange_site;
  std::array<std::string, 4> proximity_sites;
  // The parallel gripper: two slide joints opening outwards, each with a force motor of the same
  // name and a soft pad (a geom and its pad-frame site), left then right.
  std::string gripper_body;
  std::array<std::string, 2> finger_joints, pad_geoms, pad_sites;

  size_t dof() const { return joints.size(); }
  /// The chain frames the planner and the reactive controller use: TCP, flange, sensors.
  std::vector<std::string> ChainFrames() const;
};

/// Loads and validates a description; relative paths in it resolve against its own folder.
/// Throws RestockError naming the file and field (a missing key, a wrong count, a missing MJCF).
RobotDescription LoadRobotDescription(const std::string& file);

/// The description used when a scenario names none: scenes/robot/sia5f.yaml.
std::string DefaultRobotDescriptionFile();

}  // namespace restock
