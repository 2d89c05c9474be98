#include "core/backend/robot_backend.h"

#include <gtest/gtest.h>

#include <cmath>

namespace restock {
namespace {

BackendInfo TwoJointArm() {
  BackendInfo info;
  info.joints = {{"A", -1.0, 1.0, 2.0}, {"B", -0.5, 0.5, 1.0}};
  info.command_period_s = 0.02;
  return info;
}

TEST(RobotBackendTest, ValidCommandsPass) {
  const BackendInfo info = TwoJointArm();
  const std::vector<double> prev{0.0, 0.0};
  // 2 rad/s for 20 ms is 0.04 rad: exactly at the limit passes.
  EXPECT_TRUE(ValidateJointCommand(info, {{0.04, -0.02}}, &prev).ok());
}

TEST(RobotBackendTest, EachFaultIsRejectedNamingTheJointAndValue) {
  const BackendInfo info = TwoJointArm();
  const std::vector<double> prev{0.0, 0.0};
  auto msg = [&](const JointCommand& c) {
    const Status s = ValidateJointCommand(info, c, &prev);
    EXPECT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
    return s.error().message;
  };
  EXPECT_NE(msg({{0.0}}).find("1 positions"), std::string::npos);
  EXPECT_NE(msg({{NAN, 0.0}}).find("joint A"), std::string::npos);
  EXPECT_NE(msg({{0.0, 0.6}}).find("joint B: commanded position 0.6"), std::string::npos);
  EXPECT_NE(msg({{0.05, 0.0}}).find("over the limit of 2 rad/s"), std::string::npos);
}

}  // namespace
}  // namespace restock
