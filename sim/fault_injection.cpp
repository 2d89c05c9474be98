#include "sim/fault_injection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace restock {
namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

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

int CameraIndex(const World& w, const std::string& name) {
  const auto& cams = w.scenario().cameras;
  for (size_t i = 0; i < cams.size(); ++i)
    if (cams[i].name == name) return static_cast<int>(i);
  ThrowInvalid("fault: no camera '" + name + "'");
}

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
                     "region_px", "translation_m", "rotation_deg", "force_n", "duration_s"});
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
    if (s.kind == FaultSpec::Kind::kPull && s.phase == "perceive") f["phase"].Fail("a pull acts on a held product: an executed phase");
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
    out.push_back(s);
  }
  return out;
}

FaultInjector::FaultInjector(std::vector<FaultSpec> faults, uint64_t seed, std::string first_target)
    : faults_(std::move(faults)), first_target_(std::move(first_target)) {
  for (size_t i = 0; i < faults_.size(); ++i) {
    streams_.emplace_back(seed * 0x9e3779b97f4a7c15ull + 0x51ed27ull + i);
    due_s_.push_back(faults_[i].after_s.value_or(kUnknown));
    done_.push_back(false);
  }
}

void FaultInjector::BeforePerceive(MujocoBackend& backend, const std::string& target) {
  for (size_t i = 0; i < faults_.size(); ++i)
    if (!done_[i] && faults_[i].phase == "perceive" && (faults_[i].target.empty() ? first_target_ : faults_[i].target) == target) {
      current_target_ = target;
      Fire(backend, i, "perceive", -1);
    }
}

void FaultInjector::PlanTimed(const std::string& target, const std::vector<std::string>& phases,
                              const std::vector<double>& durations_s) {
  for (size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (done_[i] || f.after_s || (f.target.empty() ? first_target_ : f.target) != target) continue;
    for (size_t p = 0; p < phases.size(); ++p)
      if (phases[p] == f.phase) due_s_[i] = std::uniform_real_distribution<double>(0, durations_s[p])(streams_[i]);
  }
}

void FaultInjector::AfterCycle(MujocoBackend& backend, const std::string& target, const std::string& phase, double now_s,
                               int target_body) {
  if (target != current_target_ || phase != current_phase_) {
    current_target_ = target;
    current_phase_ = phase;
    phase_start_s_ = now_s;
  }
  for (size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (done_[i] || f.phase != phase || (f.target.empty() ? first_target_ : f.target) != target) continue;
    if (!std::isnan(due_s_[i]) && now_s - phase_start_s_ >= due_s_[i]) Fire(backend, i, phase, target_body);
  }
}

void FaultInjector::Fire(MujocoBackend& backend, size_t i, const std::string& phase, int target_body) {
  const FaultSpec& f = faults_[i];
  std::ostringstream detail;
  switch (f.kind) {
    case FaultSpec::Kind::kProximityDead:
      backend.SetProximityFault(f.sensor - 1, {MujocoBackend::ProximityFault::Mode::kDead, 0});
      detail << "prox" << f.sensor << " reads nothing";
      break;
    case FaultSpec::Kind::kProximityStuck:
      backend.SetProximityFault(f.sensor - 1, {MujocoBackend::ProximityFault::Mode::kStuck, f.stuck_value_m});
      detail << "prox" << f.sensor << " stuck at " << f.stuck_value_m << " m";
      break;
    case FaultSpec::Kind::kDepthDropout:
      backend.SetDepthDropout(f.camera, {f.regions, f.region_size_px, f.region_px});
      detail << f.camera << " frames lose " << f.regions << " squares of " << f.region_size_px << " px";
      if (f.region_px)
        detail << " and pixels [" << (*f.region_px)[0] << ", " << (*f.region_px)[2] << ") x [" << (*f.region_px)[1]
               << ", " << (*f.region_px)[3] << ")";
      break;
    case FaultSpec::Kind::kCameraKnock:
      backend.KnockCamera(CameraIndex(backend.world(), f.camera), CameraFrameOffset(f.knock_translation_m, f.knock_rotation_deg));
      detail << f.camera << " camera knocked by " << 1000 * f.knock_translation_m.norm() << " mm, rotation ("
             << f.knock_rotation_deg.transpose() << ") deg";
      break;
    case FaultSpec::Kind::kLinkLost:
      backend.InjectLinkLoss();
      detail << "link lost";
      break;
    case FaultSpec::Kind::kPull:
      if (target_body < 0) ThrowInvalid("pull fault: no target body");
      backend.Pull(target_body, f.pull_force_n, f.pull_duration_s);
      detail << "pulled with (" << f.pull_force_n.transpose() << ") N for " << f.pull_duration_s << " s";
      break;
  }
  done_[i] = true;
  fired_.push_back({ToString(f.kind), current_target_, phase, backend.world().data()->time, detail.str()});
}

std::vector<std::string> FaultInjector::Unfired() const {
  std::vector<std::string> out;
  for (size_t i = 0; i < faults_.size(); ++i)
    if (!done_[i])
      out.push_back(std::string(ToString(faults_[i].kind)) + " in " +
                    (faults_[i].target.empty() ? first_target_ : faults_[i].target) + "'s " + faults_[i].phase);
  return out;
}

}  // namespace restock
