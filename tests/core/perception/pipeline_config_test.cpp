#include "core/perception/pipeline_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/expected.h"

namespace restock {
namespace {

std::string WriteYaml(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

// Fields given are read, fields left out keep the documented defaults.
TEST(PipelineConfigTest, ReadsGivenFieldsAndKeepsDefaults) {
  const PipelineConfig defaults;
  const PipelineConfig c = LoadPipelineConfig(
      WriteYaml("restock_pipeline_ok.yaml",
                "opransac: {patience: 40, bail_out_sample: 30, fitness_threshold: 0.2, resting_starts: false,\n"
                "           resting_below_score: 0.5, resting_height_tolerance_m: 0.01}\n"
                "verify: {refined_poses: 1, identity_tolerance: 0.1, rest_on_support: false}\n"));
  EXPECT_EQ(c.opransac.patience, 40);
  EXPECT_EQ(c.opransac.bail_out_sample, 30);
  EXPECT_DOUBLE_EQ(c.opransac.fitness_threshold, 0.2);
  EXPECT_FALSE(c.opransac.resting.enabled);
  EXPECT_DOUBLE_EQ(c.opransac.resting.below_score, 0.5);
  EXPECT_DOUBLE_EQ(c.opransac.resting.height_tolerance_m, 0.01);
  EXPECT_TRUE(defaults.opransac.resting.enabled);
  EXPECT_EQ(c.verify.refined_poses, 1);
  EXPECT_FALSE(c.verify.rest_on_support);
  EXPECT_DOUBLE_EQ(c.verify.identity_tolerance, 0.1);
  EXPECT_EQ(c.opransac.max_iterations, defaults.opransac.max_iterations);  // Table 7
  EXPECT_DOUBLE_EQ(c.opransac.inlier_fraction, defaults.opransac.inlier_fraction);
  EXPECT_EQ(c.verify.candidates, defaults.verify.candidates);
}

// A bad value or an unknown key names the file and the field.
TEST(PipelineConfigTest, BadFieldsAreNamed) {
  auto expect_error = [](const std::string& text, const std::string& needle) {
    const std::string path = WriteYaml("restock_pipeline_bad.yaml", text);
    try {
      LoadPipelineConfig(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const RestockError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(needle), std::string::npos) << m;
    }
  };
  expect_error("opransac: {patience: 0}\n", "opransac.patience");
  expect_error("opransac: {bail_out_sample: -3}\n", "opransac.bail_out_sample");
  expect_error("verify: {refined_poses: 0}\n", "verify.refined_poses");
  expect_error("verify: {rivals: 2}\n", "rivals");
  expect_error("opransac: {inlier_fraction: 1.5}\n", "opransac.inlier_fraction");
  expect_error("opransac: {resting_height_tolerance_m: 0}\n", "opransac.resting_height_tolerance_m");
  expect_error("opransac: {resting_starts: maybe}\n", "opransac.resting_starts");
  expect_error("opransac: {resting_below_score: 1.5}\n", "opransac.resting_below_score");
}

}  // namespace
}  // namespace restock
