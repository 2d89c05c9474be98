// The `faults:` block of a scenario: the kinds, the phases they may fire in, and their reading.
#include "sim/scenario/faults.h"

#include <algorithm>
#include <sstream>

namespace restock {
namespace {

struct KindName {
  FaultSpec::Kind kind;
  const char* name;
};
constexpr KindName kKinds[] = {{FaultSpec::Kind::kProximityDead, "proximity_dead"},
                               {FaultSpec::Kind::kProximityStuck, "proximity_stuck"},
                               {FaultSpec::Kind::kDepthDropout, "depth_dropout"},
                               {FaultSpec::Kind::kCameraKnock, "camera_knock"},
                               {FaultSpec::Kind::kLinkLost, "link_lost"},
                               {FaultSpec::Kind::kPull, "pull"}};

bool AtCapture(FaultSpec::Kind k) { return k == FaultSpec::Kind::kDepthDropout || k == FaultSpec::Kind::kCameraKnock; }

}  // namespace

const char* ToString(FaultSpec::Kind kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k.name;
  return "unknown";
}

const std::vector<std::string>& FaultPhases() {
  static const std::vector<std::string> phases = {"perceive", "pre-grasp", "grasp", "manipulation", "release", "retreat"};
  return phases;
}

std::vector<FaultSpec> ReadFaults(const Field& list, const std::vector<CameraConfig>& cameras) {
  std::vector<FaultSpec> out;
  for (size_t i = 0; i < list.SizeAtMost(kMaxFaults); ++i) {
    const Field f = list.At(i);
    f.RequireKeysIn({"type", "target", "phase", "after_s", "sensor", "value_m", "camera", "regions", "size_px",
                     "region_px", "translation_m", "rotation_deg", "force_n", "duration_s", "product"});
    FaultSpec s;
    const std::string type = f["type"].AsString();
    const auto kind = std::find_if(std::begin(kKinds), std::end(kKinds), [&](const KindName& k) { return type == k.name; });
    if (kind == std::end(kKinds))
      f["type"].Fail("unknown fault '" + type + "' (known: proximity_dead, proximity_stuck, depth_dropout, "
                     "camera_knock, link_lost, pull)");
    s.kind = kind->kind;
    s.target = f.Get("target", std::string());
    s.phase = f.Get("phase", std::string(AtCapture(s.kind) ? "perceive" : "manipulation"));
    const auto& phases = FaultPhases();
    if (std::find(phases.begin(), phases.end(), s.phase) == phases.end())
      f["phase"].Fail("unknown phase '" + s.phase + "' (perceive, pre-grasp, grasp, manipulation, release, retreat)");
    if (AtCapture(s.kind) && s.phase != "perceive") f["phase"].Fail("a " + type + " fault acts on the capture: phase perceive");
    if (s.kind == FaultSpec::Kind::kPull && s.phase == "perceive") f["phase"].Fail("a pull acts during motion: an executed phase");
    if (f.Has("after_s") && f["after_s"].AsString() != "random")
      s.after_s = CheckRange(f["after_s"], f["after_s"].AsDouble(), 0, 600);
    s.sensor = static_cast<int>(GetInRange(f, "sensor", s.sensor, 1, 4));
    s.stuck_value_m = GetInRange(f, "value_m", s.stuck_value_m, 0, 5);
    s.camera = f.Get("camera", s.camera);
    if (std::none_of(cameras.begin(), cameras.end(), [&](const CameraConfig& c) { return c.name == s.camera; }))
      f["camera"].Fail("no camera '" + s.camera + "' in the scenario");
    s.regions = static_cast<int>(GetInRange(f, "regions", f.Has("region_px") ? 0 : s.regions, 0, 100));
    s.region_size_px = static_cast<int>(GetInRange(f, "size_px", s.region_size_px, 1, 2000));
    if (f.Has("region_px")) {
      const auto r = f["region_px"].AsDoubles(4);
      if (!(r[0] < r[2] && r[1] < r[3])) f["region_px"].Fail("needs u0 < u1 and v0 < v1");
      s.region_px = std::array<int, 4>{int(r[0]), int(r[1]), int(r[2]), int(r[3])};
    }
    if (f.Has("translation_m")) s.knock_translation_m = f["translation_m"].AsVec3();
    if (f.Has("rotation_deg")) s.knock_rotation_deg = f["rotation_deg"].AsVec3();
    if (s.knock_translation_m.norm() > 0.2 || s.knock_rotation_deg.cwiseAbs().maxCoeff() > 45)
      f.Fail("a knock beyond 0.2 m or 45 deg is not a knock");
    if (f.Has("force_n")) s.pull_force_n = f["force_n"].AsVec3();
    if (s.pull_force_n.norm() > 200) f["force_n"].Fail("a pull beyond 200 N is not a pull");
    s.pull_duration_s = GetInRange(f, "duration_s", s.pull_duration_s, 0, 60);
    if (f.Has("product") && s.kind != FaultSpec::Kind::kPull) f["product"].Fail("only a pull acts on a product");
    s.pull_product = f.Get("product", std::string());
    out.push_back(s);
  }
  return out;
}

}  // namespace restock
