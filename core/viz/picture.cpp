#include "core/viz/picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>
#include <stb/stb_easy_font.h>

namespace restock {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3) {
  for (size_t i = 0; i < rgb.size(); i += 3) std::copy(fill.begin(), fill.end(), rgb.begin() + i);
}

void Image::Set(int u, int v, Rgb c) {
  if (u < 0 || v < 0 || u >= width || v >= height) return;
  std::copy(c.begin(), c.end(), rgb.begin() + (static_cast<size_t>(v) * width + u) * 3);
}

Rgb Image::Get(int u, int v) const {
  const size_t i = (static_cast<size_t>(v) * width + u) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Status WritePng(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0)
    return MakeError(ErrorCode::kInvalidArgument, "empty image for '" + path + "'");
  if (!stbi_write_png(path.c_str(), image.width, image.height, 3, image.rgb.data(), image.width * 3))
    return MakeError(ErrorCode::kNotFound, "cannot write PNG file '" + path + "'");
  return Status::Ok();
}

Expected<Image> ReadPng(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  if (!stbi_info(path.c_str(), &w, &h, &channels))
    return MakeError(ErrorCode::kParseError, "'" + path + "' is not a readable PNG: " + stbi_failure_reason());
  if (static_cast<double>(w) * h > 1e8)
    return MakeError(ErrorCode::kInvalidArgument, "'" + path + "' is " + std::to_string(w) + " x " + std::to_string(h) +
                                                      " pixels, over the 100-megapixel limit");
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data) return MakeError(ErrorCode::kParseError, "'" + path + "' is not a readable PNG: " + stbi_failure_reason());
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
  stbi_image_free(data);
  return img;
}

std::string EncodePng(const Image& image) {
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
  };
  stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3);
  return bytes;
}

Image Downscaled(const Image& image, int max_width) {
  if (image.width <= max_width || max_width < 1) return image;
  const int factor = (image.width + max_width - 1) / max_width;
  Image out(image.width / factor, image.height / factor);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u) {
      std::array<int, 3> sum{};
      for (int dv = 0; dv < factor; ++dv)
        for (int du = 0; du < factor; ++du) {
          const Rgb c = image.Get(u * factor + du, v * factor + dv);
          for (int k = 0; k < 3; ++k) sum[k] += c[k];
        }
      const int n = factor * factor;
      out.Set(u, v, {static_cast<uint8_t>(sum[0] / n), static_cast<uint8_t>(sum[1] / n), static_cast<uint8_t>(sum[2] / n)});
    }
  return out;
}

Rgb Turbo(double t) {
  // Polynomial fit of the Turbo colour map (Mikhailov, Google AI blog 2019).
  t = std::clamp(t, 0.0, 1.0);
  const double r = 0.13572138 + t * (4.61539260 + t * (-42.66032258 + t * (132.13108234 +
                   t * (-152.94239396 + t * 59.28637943))));
  const double g = 0.09140261 + t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 +
                   t * (4.27729857 + t * 2.82956604))));
  const double b = 0.10667330 + t * (12.64194608 + t * (-60.58204836 + t * (110.36276771 +
                   t * (-89.90310912 + t * 27.34824973))));
  auto to8 = [](double x) { return static_cast<uint8_t>(std::clamp(x, 0.0, 1.0) * 255.0 + 0.5); };
  return {to8(r), to8(g), to8(b)};
}

Rgb LabelColour(int label) {
  if (label <= 0) return {40, 40, 40};
  // Golden-ratio hue steps give neighbouring labels far-apart colours.
  const double h = std::fmod(label * 0.618033988749895, 1.0) * 6.0;
  const double x = 1.0 - std::fabs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = 1; g = x; break;
    case 1: r = x; g = 1; break;
    case 2: g = 1; b = x; break;
    case 3: g = x; b = 1; break;
    case 4: r = x; b = 1; break;
    default: r = 1; b = x; break;
  }
  auto to8 = [](double v) { return static_cast<uint8_t>(60 + 195 * v); };
  return {to8(r), to8(g), to8(b)};
}

void DrawLine(Image& img, Eigen::Vector2d a, Eigen::Vector2d b, Rgb c, int thickness) {
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
    for (int du = -thickness / 2; du <= thickness / 2; ++du)
      for (int dv = -thickness / 2; dv <= thickness / 2; ++dv)
        img.Set(static_cast<int>(std::floor(p.x())) + du, static_cast<int>(std::floor(p.y())) + dv, c);
  }
}

void DrawDisc(Image& img, Eigen::Vector2d centre, double radius, Rgb c) {
  const int r = static_cast<int>(std::ceil(radius));
  for (int dv = -r; dv <= r; ++dv)
    for (int du = -r; du <= r; ++du)
      if (du * du + dv * dv <= radius * radius)
        img.Set(static_cast<int>(centre.x()) + du, static_cast<int>(centre.y()) + dv, c);
}

void DrawText(Image& img, int u, int v, const std::string& text, Rgb c, int scale) {
  // stb_easy_font emits quads (4 vertices of 16 bytes: x, y, z floats and a colour).
  static thread_local std::vector<char> buffer(60000);
  const int quads = stb_easy_font_print(0, 0, const_cast<char*>(text.c_str()), nullptr,
                                        buffer.data(), static_cast<int>(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    const float* v0 = reinterpret_cast<const float*>(buffer.data() + q * 64);
    const float* v2 = reinterpret_cast<const float*>(buffer.data() + q * 64 + 32);
    for (int y = static_cast<int>(v0[1] * scale); y < static_cast<int>(v2[1] * scale); ++y)
      for (int x = static_cast<int>(v0[0] * scale); x < static_cast<int>(v2[0] * scale); ++x)
        img.Set(u + x, v + y, c);
  }
}

Image DepthPicture(const DepthImage& depth, double lo_m, double hi_m) {
  const int w = depth.intrinsics.width, h = depth.intrinsics.height;
  const int bar_w = std::max(90, w / 10);
  Image img(w + bar_w, h, {255, 255, 255});
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth.at(u, v);
      img.Set(u, v, std::isfinite(z) ? Turbo((z - lo_m) / (hi_m - lo_m)) : Rgb{0, 0, 0});
    }
  // Scale bar: near at the top, far at the bottom, five labelled ticks in metres.
  const int top = h / 10, bottom = h - h / 10, x0 = w + 10, x1 = w + 10 + bar_w / 4;
  for (int v = top; v <= bottom; ++v) {
    const Rgb c = Turbo(static_cast<double>(v - top) / (bottom - top));
    for (int u = x0; u < x1; ++u) img.Set(u, v, c);
  }
  const int scale = std::max(1, h / 360);
  for (int k = 0; k <= 4; ++k) {
    const int v = top + (bottom - top) * k / 4;
    char label[32];
    std::snprintf(label, sizeof(label), "%.2f m", lo_m + (hi_m - lo_m) * k / 4.0);
    DrawLine(img, {double(x1), double(v)}, {double(x1 + 4), double(v)}, {0, 0, 0});
    DrawText(img, x1 + 6, v - 3 * scale, label, {0, 0, 0}, scale);
  }
  DrawText(img, x0, top - 12 * scale, "depth", {0, 0, 0}, scale);
  DrawText(img, x0, bottom + 4 * scale, "black: invalid", {0, 0, 0}, std::max(1, scale - 1));
  return img;
}

bool ProjectToView(const SplatView& view, const Eigen::Vector3d& p_F, Eigen::Vector2d* uv) {
  const Eigen::Vector3d p_V = view.X_FV.inverse() * p_F;
  if (p_V.z() <= 1e-6) return false;
  const auto& K = view.intrinsics;
  *uv = Eigen::Vector2d(K.fx * p_V.x() / p_V.z() + K.cx, K.fy * p_V.y() / p_V.z() + K.cy);
  return true;
}

Image SplatPoints(const std::vector<Eigen::Vector3f>& points, const std::vector<Rgb>& colours,
                  const SplatView& view, Rgb background) {
  const auto& K = view.intrinsics;
  Image img(K.width, K.height, background);
  std::vector<float> zbuf(static_cast<size_t>(K.width) * K.height,
                          std::numeric_limits<float>::infinity());
  const Eigen::Isometry3f X_VF = view.X_FV.inverse().cast<float>();
  const int r = view.point_radius_px;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const Eigen::Vector3f p = X_VF * points[i];
    if (p.z() <= 1e-6f) continue;
    const int u = static_cast<int>(K.fx * p.x() / p.z() + K.cx);
    const int v = static_cast<int>(K.fy * p.y() / p.z() + K.cy);
    for (int dv = -r; dv <= r; ++dv)
      for (int du = -r; du <= r; ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= K.width || vv >= K.height) continue;
        float& z = zbuf[static_cast<size_t>(vv) * K.width + uu];
        if (p.z() < z) {
          z = p.z();
          img.Set(uu, vv, colours[i]);
        }
      }
  }
  return img;
}

}  // namespace restock
