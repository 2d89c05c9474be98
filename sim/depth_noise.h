// The depth camera model between the renderer's ideal depth and what the core receives: invalid
// pixels out of range and at depth edges, axial noise growing with the square of the distance,
// random dropouts. Parameters and their sources: docs/world.md.
#pragma once

#include <cstdint>

#include "core/geometry/camera.h"
#include "sim/scenario.h"

namespace restock {

/// RMS axial error of an active stereo camera at depth z: z^2 * subpixel / (f * baseline)
/// (Intel, "Tuning depth cameras for best performance", the depth RMS error formula).
double StereoDepthSigma(double z_m, double focal_px, const DepthNoiseConfig& noise);

/// Applies the camera model in place; the same seed gives the same image.
void ApplyDepthNoise(DepthImage& image, const DepthNoiseConfig& noise, uint64_t seed);

/// A standard normal draw from a 64-bit generator word pair (Box-Muller), identical on every
/// standard library.
double StandardNormal(uint64_t a, uint64_t b);

}  // namespace restock
