#include "core/perception/recognizer.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace restock {
namespace {

// The scene's verification cache: keyed by method, cluster and model, shared by copies of the
// scene, and safe to fill from several threads.
TEST(VerificationCacheTest, KeysByMethodClusterAndModelAndIsSharedByCopies) {
  SceneSegmentation scene;
  EXPECT_FALSE(scene.verified->Find("fast", 0, "A"));
  scene.verified->Put("fast", 0, "A", 0.8);
  const SceneSegmentation copy = scene;
  ASSERT_TRUE(copy.verified->Find("fast", 0, "A"));
  EXPECT_DOUBLE_EQ(*copy.verified->Find("fast", 0, "A"), 0.8);
  EXPECT_FALSE(copy.verified->Find("paper", 0, "A"));
  EXPECT_FALSE(copy.verified->Find("fast", 1, "A"));
  EXPECT_FALSE(copy.verified->Find("fast", 0, "B"));
  EXPECT_FALSE(SceneSegmentation{}.verified->Find("fast", 0, "A"));  // a new scene starts empty
  std::vector<std::thread> writers;
  for (int t = 0; t < 4; ++t)
    writers.emplace_back([&, t] {
      for (int k = 0; k < 1000; ++k) scene.verified->Put("fast", k, std::to_string(t), k * 0.001);
    });
  for (auto& w : writers) w.join();
  for (int t = 0; t < 4; ++t) EXPECT_DOUBLE_EQ(*scene.verified->Find("fast", 999, std::to_string(t)), 0.999);
}

}  // namespace
}  // namespace restock
