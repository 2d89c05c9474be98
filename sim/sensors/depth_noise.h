// The depth camera model between the renderer's ideal depth and what the core receives. The stereo
// model (the default) follows an active-stereo camera: the other imager's occlusion shadow, veils
// and flying pixels at depth edges, holes at grazing angles, disparity noise that grows with the
// surface's angle and is spatially correlated, then disparity and depth-unit quantisation. The
// simple model is the white axial noise used before. Equations and sources: docs/world.md.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/camera.h"
#include "sim/scenario/scenario.h"

namespace restock {

/// RMS axial error of an active stereo camera at depth z, head-on: z^2 * subpixel / (f * baseline)
/// (Intel, "Tuning depth cameras for best performance", the depth RMS error formula).
double StereoDepthSigma(double z_m, double focal_px, const DepthNoiseConfig& noise);

/// RMS disparity error [px] on a surface whose normal is theta from the line of sight:
/// subpixel * (1 + angle_gain * theta^2 / (pi/2 - theta)^2), the angle term of Nguyen et al. 2012.
double DisparitySigma(double theta_rad, const DepthNoiseConfig& noise);

/// Probability that a pixel seeing its surface at theta from the normal is a hole.
double GrazingHoleProbability(double theta_rad, const DepthNoiseConfig& noise);

/// Angle [rad] between each pixel's line of sight and its surface normal, from the depth image's
/// own neighbours (NaN where there is no depth or no neighbour on the same surface).
std::vector<float> IncidenceAngles(const DepthImage& image, double edge_jump_m);

/// True where the second imager, `baseline_m` along the image's +x, cannot see the surface the
/// reference imager sees: behind a surface nearer by more than `edge_jump_m`, or outside its image
/// (the band along the left edge).
std::vector<uint8_t> StereoShadow(const DepthImage& image, double baseline_m, double edge_jump_m);

/// Each pixel's surface optics (row-major, the image's size); empty vectors: every surface matte
/// (core/catalog/product_catalog.h's defaults), and no material holes.
struct SurfaceMap {
  std::vector<float> albedo, specular;
};

/// Probability that a pixel is a hole because its surface, z metres away and seen theta from its
/// normal, is too dark to return the pattern (signal = albedo (1 - specular) (reference / z)^2,
/// linear between the two signal levels) or glares like a mirror (specular exp(-theta^2 / 2 lobe^2)).
double MaterialHoleProbability(double z_m, double theta_rad, double albedo, double specular,
                               const DepthNoiseConfig& noise);

/// Applies the camera model in place; the same seed gives the same image on any thread count.
/// `surfaces` feeds the stereo model's material holes.
void ApplyDepthNoise(DepthImage& image, const DepthNoiseConfig& noise, uint64_t seed, const SurfaceMap& surfaces = {});

/// A standard normal draw from a 64-bit generator word pair (Box-Muller), identical on every
/// standard library.
double StandardNormal(uint64_t a, uint64_t b);

}  // namespace restock
