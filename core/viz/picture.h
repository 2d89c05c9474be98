// Debug pictures shared by every verb: an RGB image type, PNG output, colour maps, a scale bar,
// lines, text and point splats. Nothing here knows where the pixels came from.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/geometry/camera.h"

namespace restock {

using Rgb = std::array<uint8_t, 3>;

/// An 8-bit RGB image, row-major, row 0 at the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // (height * width * 3)

  Image() = default;
  Image(int w, int h, Rgb fill = {0, 0, 0});
  void Set(int u, int v, Rgb c);  // ignores pixels outside the image
  Rgb Get(int u, int v) const;
};

/// Writes a PNG; errors name the path.
Status WritePng(const Image& image, const std::string& path);

/// Reads a PNG as RGB; errors name the path. Images over 100 megapixels are refused.
Expected<Image> ReadPng(const std::string& path);

/// The PNG file's bytes, in memory (for inlining into a page).
std::string EncodePng(const Image& image);

/// A box-filtered copy at most `max_width` wide (the image itself when narrower).
Image Downscaled(const Image& image, int max_width);

/// Google's Turbo colour map at t in [0, 1].
Rgb Turbo(double t);

/// A distinct colour for each small integer label (0 is dark grey, for "background").
Rgb LabelColour(int label);

/// Colour-maps a metric depth image over [lo, hi] m (NaN black), with a labelled scale bar.
Image DepthPicture(const DepthImage& depth, double lo_m, double hi_m);

/// Draws a line, a filled disc, and text (stb_easy_font, `scale` pixels per font unit).
void DrawLine(Image& img, Eigen::Vector2d a, Eigen::Vector2d b, Rgb c, int thickness = 1);
void DrawDisc(Image& img, Eigen::Vector2d centre, double radius, Rgb c);
void DrawText(Image& img, int u, int v, const std::string& text, Rgb c, int scale = 2);

/// A point splat seen by a virtual pinhole camera X_FV (frame F of the points), z-buffered,
/// each point coloured by `colour_of(index)`.
struct SplatView {
  CameraIntrinsics intrinsics;
  Pose X_FV;  // the viewing camera in the points' frame, optical convention
  int point_radius_px = 1;
};
Image SplatPoints(const std::vector<Eigen::Vector3f>& points, const std::vector<Rgb>& colours,
                  const SplatView& view, Rgb background = {255, 255, 255});

/// Projects p_F through the view into pixel coordinates; false when behind the camera.
bool ProjectToView(const SplatView& view, const Eigen::Vector3d& p_F, Eigen::Vector2d* uv);

}  // namespace restock
