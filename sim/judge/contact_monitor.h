// Ground-truth contact watch for the judges (never used by core/): the hardest press, in the
// current contacts, of the robot on a fixture or stocked product, or of the product it holds on
// anything but its supports. The reactive benchmark and the task judge count collisions with it.
#pragma once

#include <string>
#include <vector>

#include "sim/world/world.h"

namespace restock {

/// What counts as a press.
struct PressRules {
  std::vector<std::string> fixture_prefixes = {"shelf", "tray", "pedestal"};  // world geoms that count
  std::vector<std::string> held_supports;  // world geoms the held product may rest on (its board)
};

/// The largest normal force of such a contact now, and the pair ("pad_left / product:A_0").
struct Press {
  double force_n = 0;
  std::string pair;
};

/// `held_body` is the product in the gripper (-1: none); stock is every product of role "shelf".
Press LargestPress(const World& world, int held_body, const PressRules& rules);

/// A product touched now by the robot or by the product it holds, and by which geom.
struct Touch {
  int product_body = -1;
  std::string by;  // "link_r_geom25", "product:F", ...
};

/// Every such contact now (the held product's own contacts with the hand are not touches).
std::vector<Touch> RobotTouches(const World& world, int held_body);

}  // namespace restock
