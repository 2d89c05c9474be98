#include "sim/task/fault_injection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sim/sensors/ground_truth.h"

namespace restock {
namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

int CameraIndex(const World& w, const std::string& name) {
  const auto& cams = w.scenario().cameras;
  for (size_t i = 0; i < cams.size(); ++i)
    if (cams[i].name == name) return static_cast<int>(i);
  ThrowInvalid("fault: no camera '" + name + "'");
}

}  // namespace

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
    case FaultSpec::Kind::kPull: {
      const int body = f.pull_product.empty() ? target_body : ProductBody(backend.world(), f.pull_product);
      if (body < 0) ThrowInvalid("pull fault: no target body");
      backend.Pull(body, f.pull_force_n, f.pull_duration_s);
      if (!f.pull_product.empty()) detail << f.pull_product << " ";
      detail << "pulled with (" << f.pull_force_n.transpose() << ") N for " << f.pull_duration_s << " s";
      break;
    }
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
