// Off-screen rendering of the world's cameras: colour, metric depth and ground-truth segmentation.
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <string>
#include <vector>

#include "core/geometry/camera.h"
#include "core/viz/picture.h"
#include "sim/sensors/gl_context.h"
#include "sim/world/world.h"

namespace restock {

/// Per-pixel ground truth: the model body each pixel shows (-1: nothing), for scoring only.
struct SegmentationImage {
  int width = 0, height = 0;
  std::vector<int> body;  // (height * width), row 0 at the top
};

/// Extra geometry drawn into a picture (rays, paths); called with the scene before rendering.
using SceneDecorator = std::function<void(mjvScene&)>;

/// Renders a World's cameras. Borrows the GL context and the world; both must outlive it.
class Renderer {
 public:
  Renderer(GlContext& gl, const World& world);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Metric depth along the optical axis [m]; NaN where nothing is within zfar. Noise-free.
  /// With `segmentation`, the same pass also labels each pixel (half the cost of two renders).
  DepthImage RenderDepth(int camera_index, SegmentationImage* segmentation = nullptr);
  Image RenderColour(int camera_index, const SceneDecorator& decorate = nullptr);
  SegmentationImage RenderSegmentation(int camera_index);
  /// Colour picture from a free viewpoint (look-at), for debugging views.
  Image RenderColourFrom(const Vec3& eye, const Vec3& target, int width, int height,
                         const SceneDecorator& decorate = nullptr);

  /// Intrinsics of a scenario camera as rendered.
  CameraIntrinsics Intrinsics(int camera_index) const;

 private:
  void Render(const mjvCamera& cam, int width, int height, bool segmentation, bool depth_only,
              const SceneDecorator& decorate);
  SegmentationImage LabelsFromRender(int width, int height) const;
  GlContext& gl_;
  const World& world_;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  std::vector<unsigned char> rgb_;
  std::vector<float> depth_;
};

}  // namespace restock
