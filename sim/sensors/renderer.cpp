#include "sim/sensors/renderer.h"

#include <cmath>
#include <limits>

namespace restock {

Renderer::Renderer(GlContext& gl, const World& world) : gl_(gl), world_(world) {
  gl_.MakeCurrent();
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(world.model(), &scene_, 4000);
  mjr_makeContext(world.model(), &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN)
    throw RestockError(MakeError(ErrorCode::kUnavailable, "MuJoCo: no off-screen framebuffer"));
}

Renderer::~Renderer() {
  gl_.MakeCurrent();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

CameraIntrinsics Renderer::Intrinsics(int camera_index) const {
  const CameraConfig& c = world_.scenario().cameras.at(camera_index);
  return IntrinsicsFromFovy(c.width, c.height, world_.model()->cam_fovy[world_.ids().camera[camera_index]]);
}

void Renderer::Render(const mjvCamera& cam, int width, int height, bool segmentation,
                      bool depth_only, const SceneDecorator& decorate) {
  gl_.MakeCurrent();
  if (width > context_.offWidth || height > context_.offHeight)
    throw RestockError(MakeError(ErrorCode::kInvalidArgument,
        "render size " + std::to_string(width) + "x" + std::to_string(height) +
        " exceeds the off-screen buffer " + std::to_string(context_.offWidth) + "x" +
        std::to_string(context_.offHeight)));
  // mjv_updateScene only reads the state; its signature predates const-correctness.
  mjv_updateScene(world_.model(), const_cast<mjData*>(world_.data()), &option_, nullptr,
                  const_cast<mjvCamera*>(&cam), mjCAT_ALL, &scene_);
  if (decorate) decorate(scene_);
  // Depth and labels need no shading; dropping it makes a depth frame several times cheaper.
  scene_.flags[mjRND_SHADOW] = !(segmentation || depth_only);
  scene_.flags[mjRND_REFLECTION] = 0;
  scene_.flags[mjRND_SKYBOX] = 0;
  scene_.flags[mjRND_SEGMENT] = segmentation;
  scene_.flags[mjRND_IDCOLOR] = segmentation;
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &scene_, &context_);
  rgb_.resize(static_cast<size_t>(width) * height * 3);
  depth_.resize(static_cast<size_t>(width) * height);
  mjr_readPixels(depth_only ? nullptr : rgb_.data(), depth_.data(), viewport, &context_);
}

namespace {

mjvCamera FixedCamera(int id) {
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FIXED;
  cam.fixedcamid = id;
  return cam;
}

// OpenGL rows run bottom-up; ours top-down.
size_t FlippedIndex(int u, int v, int width, int height) {
  return static_cast<size_t>(height - 1 - v) * width + u;
}

Image ToImage(const std::vector<unsigned char>& rgb, int width, int height) {
  Image img(width, height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const size_t i = FlippedIndex(u, v, width, height) * 3;
      img.Set(u, v, {rgb[i], rgb[i + 1], rgb[i + 2]});
    }
  return img;
}

}  // namespace

DepthImage Renderer::RenderDepth(int camera_index, SegmentationImage* segmentation) {
  const CameraConfig& c = world_.scenario().cameras.at(camera_index);
  // Segment colours change no depth: one pass serves both.
  Render(FixedCamera(world_.ids().camera[camera_index]), c.width, c.height, segmentation != nullptr,
         segmentation == nullptr, nullptr);
  if (segmentation) *segmentation = LabelsFromRender(c.width, c.height);
  const mjModel* m = world_.model();
  const double extent = m->stat.extent;
  const double znear = m->vis.map.znear * extent, zfar = m->vis.map.zfar * extent;
  DepthImage out;
  out.intrinsics = Intrinsics(camera_index);
  out.depth_m.resize(depth_.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const double d = depth_[FlippedIndex(u, v, c.width, c.height)];
      // Invert the perspective depth mapping of the [znear, zfar] frustum.
      out.depth_m[static_cast<size_t>(v) * c.width + u] =
          d >= 1.0 ? nan : static_cast<float>(znear / (1.0 - d * (1.0 - znear / zfar)));
    }
  return out;
}

Image Renderer::RenderColour(int camera_index, const SceneDecorator& decorate) {
  const CameraConfig& c = world_.scenario().cameras.at(camera_index);
  Render(FixedCamera(world_.ids().camera[camera_index]), c.width, c.height, false, false, decorate);
  return ToImage(rgb_, c.width, c.height);
}

Image Renderer::RenderColourFrom(const Vec3& eye, const Vec3& target, int width, int height,
                                 const SceneDecorator& decorate) {
  // A free camera orbiting `target`: MuJoCo parameterizes it by azimuth, elevation and distance.
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  const Vec3 d = eye - target;
  for (int k = 0; k < 3; ++k) cam.lookat[k] = target[k];
  cam.distance = d.norm();
  cam.azimuth = std::atan2(-d.y(), -d.x()) * 180.0 / M_PI;
  cam.elevation = -std::asin(d.z() / d.norm()) * 180.0 / M_PI;
  // The free camera uses the model's global fovy (45 deg); the off-screen size bounds the picture.
  Render(cam, width, height, false, false, decorate);
  return ToImage(rgb_, width, height);
}

SegmentationImage Renderer::RenderSegmentation(int camera_index) {
  const CameraConfig& c = world_.scenario().cameras.at(camera_index);
  Render(FixedCamera(world_.ids().camera[camera_index]), c.width, c.height, true, false, nullptr);
  return LabelsFromRender(c.width, c.height);
}

SegmentationImage Renderer::LabelsFromRender(int width, int height) const {
  SegmentationImage seg;
  seg.width = width;
  seg.height = height;
  seg.body.assign(static_cast<size_t>(width) * height, -1);
  const mjModel* m = world_.model();
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const size_t i = FlippedIndex(u, v, width, height) * 3;
      // IDCOLOR encodes the scene geom index + 1 in the 24 colour bits.
      const int segid = rgb_[i] + (rgb_[i + 1] << 8) + (rgb_[i + 2] << 16) - 1;
      if (segid < 0 || segid >= scene_.ngeom) continue;
      const mjvGeom& g = scene_.geoms[segid];
      if (g.objtype == mjOBJ_GEOM && g.objid >= 0)
        seg.body[static_cast<size_t>(v) * width + u] = m->geom_bodyid[g.objid];
    }
  return seg;
}

}  // namespace restock
