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

/// The camera model with its frame-sized scratch buffers, kept from frame to frame: fresh buffers
/// cost page faults that were a third of the stereo model's time at 1280x720. One per capture
/// stream; not shared between threads.
class DepthCameraModel {
 public:
  /// Applies the model in place; the same seed gives the same image on any thread count and
  /// whatever frames came before. `surfaces` feeds the stereo model's material holes.
  void Apply(DepthImage& image, const DepthNoiseConfig& noise, uint64_t seed, const SurfaceMap& surfaces = {});

 private:
  std::vector<float> clean_, low_, high_, theta_, white_, field_;
  std::vector<uint8_t> shadow_;
};

/// The same with buffers of its own (one frame, or tests).
void ApplyDepthNoise(DepthImage& image, const DepthNoiseConfig& noise, uint64_t seed, const SurfaceMap& surfaces = {});

/// SplitMix64 (Steele, Lea and Flood 2014): a tiny, fast 64-bit generator, the same on every machine.
struct SplitMix64 {
  uint64_t state;
  uint64_t operator()() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
};

/// A standard normal draw by the ziggurat method (Marsaglia and Tsang 2000, in Doornik's 2005
/// ZIGNOR form: 128 layers, the layer index and the abscissa from separate bits). About 99% of
/// draws cost one generator word and a table lookup where Box-Muller costs a logarithm and a
/// sine: what lets the stereo model run at camera rate. The same words give the same number on
/// every machine.
double ZigguratNormal(SplitMix64& rng);

/// A standard normal draw from a 64-bit generator word pair (Box-Muller), identical on every
/// standard library (the proximity rays' noise).
double StandardNormal(uint64_t a, uint64_t b);

}  // namespace restock
