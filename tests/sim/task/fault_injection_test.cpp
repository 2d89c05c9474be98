#include "sim/task/fault_injection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/geometry/camera.h"
#include "sim/scenario/repository_root.h"
#include "sim/sensors/ground_truth.h"
#include "sim/task/task_run.h"
#include "sim/world/world.h"
#include "tests/sim/test_worlds.h"

namespace restock {
namespace {

// The default scene with a `faults:` block appended, as a file.
std::string SceneWithFaults(const std::string& name, const std::string& faults_yaml) {
  return testing::DefaultSceneWith("faults_" + name, "faults:\n" + faults_yaml);
}

// One turn of F (the default scene's target that reaches execution), then any `more` targets, watched: the backend time
// of every executed cycle, the arm after the run.
struct Watched {
  TaskRunResult result;
  std::vector<double> cycle_times_s;
  VecX q_command_last, q_after, qd_after;
  size_t owed = 0;  // targets asked for
};

Watched RunF(const std::string& scenario, const std::vector<std::string>& more = {}) {
  GlContext gl;
  TaskRunOptions o;
  o.scenario = scenario;
  o.targets = {"F"};
  o.targets.insert(o.targets.end(), more.begin(), more.end());
  Watched w;
  w.owed = o.targets.size();
  TaskWatch watch;
  watch.cycle = [&](const World& world, const TargetRecord&, const ExecutionSample& s) {
    w.cycle_times_s.push_back(world.data()->time);
    w.q_command_last = s.q_command;
  };
  watch.scene = [&](World& world, Renderer*, const std::string& moment) {
    if (moment != "after") return;
    const int dof = static_cast<int>(world.robot().dof());
    w.q_after.resize(dof);
    w.qd_after.resize(dof);
    for (int i = 0; i < dof; ++i) {
      w.q_after[i] = world.data()->qpos[world.ids().arm_qpos[i]];
      w.qd_after[i] = world.data()->qvel[world.ids().arm_dof[i]];
    }
  };
  w.result = RunShelfRefill(o, gl, watch);
  return w;
}

// F's record; every target owed is recorded, tried or not.
const TargetRecord& TurnOfF(const Watched& w) {
  EXPECT_EQ(w.result.targets.size(), w.owed);
  EXPECT_EQ(w.result.targets.at(0).label, "F");
  return w.result.targets.at(0);
}

void ExpectFiredOnce(const Watched& w, const std::string& kind) {
  ASSERT_EQ(w.result.faults_fired.size(), 1u);
  EXPECT_EQ(w.result.faults_fired[0].kind, kind);
  EXPECT_TRUE(w.result.faults_unfired.empty());
}

// The one fault of `kind` fired, and the turn ended with `cause` after the executor's `stop`.
const TargetRecord& ExpectOutcome(const Watched& w, const std::string& kind, FailureCause cause, ExecutionStop stop) {
  ExpectFiredOnce(w, kind);
  const TargetRecord& r = TurnOfF(w);
  EXPECT_EQ(r.cause, cause) << ToString(r.cause) << ": " << r.message;
  EXPECT_EQ(r.execution.stop, stop) << ToString(r.execution.stop);
  return r;
}

// No cycle completes after the fault: the executor stops in the cycle that meets it.
void ExpectStoppedWithinOneCycle(const Watched& w) {
  ASSERT_FALSE(w.cycle_times_s.empty());
  EXPECT_LE(w.cycle_times_s.back(), w.result.faults_fired.at(0).at_s + 1e-9);
}

TEST(FaultInjectionTest, BadFaultsAreNamed) {
  auto message = [](const std::string& name, const std::string& yaml) {
    return testing::ScenarioError(SceneWithFaults(name, yaml));
  };
  EXPECT_NE(message("kind", "  - {type: gremlin}\n").find("unknown fault 'gremlin'"), std::string::npos);
  EXPECT_NE(message("phase", "  - {type: link_lost, phase: lunch}\n").find("unknown phase 'lunch'"), std::string::npos);
  EXPECT_NE(message("pull", "  - {type: pull, phase: perceive}\n").find("faults[0].phase"), std::string::npos);
  EXPECT_NE(message("sensor", "  - {type: proximity_dead, sensor: 5}\n").find("faults[0]"), std::string::npos);
  EXPECT_NE(message("camera", "  - {type: camera_knock, camera: roof}\n").find("'roof'"), std::string::npos);
  EXPECT_NE(message("product", "  - {type: link_lost, product: C}\n").find("faults[0].product"), std::string::npos);
}

// Link lost mid-carry: the executor stops in that cycle; the robot's controller holds the last set
// point, so one second later the arm stands at it (servo error under gravity compensation: none
// beyond the physics' own, 1 mrad) and still. The run stops there, and K, owed after F, is
// recorded as the run's failure (not_tried), not left out of the record.
TEST(FaultInjectionTest, LinkLostMidMotionStopsWithinOneCycleWithTheArmStill) {
  const Watched w = RunF(SceneWithFaults("link", "  - {type: link_lost, target: F, phase: manipulation, after_s: 1.0}\n"), {"K"});
  ASSERT_EQ(w.result.targets.size(), 2u);
  const TargetRecord& k = w.result.targets[1];
  EXPECT_EQ(k.label, "K");
  EXPECT_EQ(k.cause, FailureCause::kNotTried) << ToString(k.cause);
  EXPECT_FALSE(k.success());
  EXPECT_NE(k.message.find("not tried: the run stopped after 'F' (link_lost)"), std::string::npos) << k.message;
  EXPECT_TRUE(k.times.empty());  // nothing of its turn ran
  ExpectOutcome(w, "link_lost", FailureCause::kLinkLost, ExecutionStop::kLinkLost);
  ExpectStoppedWithinOneCycle(w);
  ASSERT_EQ(w.q_after.size(), 7);  // the SIA5F
  ASSERT_EQ(w.q_command_last.size(), 7);  // a turn that never moved has no last command
  EXPECT_LT((w.q_after - w.q_command_last).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(w.qd_after.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_FALSE(w.result.stopped_early.empty());
}

// A faulty proximity sensor ends the turn as the sensor's lost link (the executor holds), with a
// message naming it, `cycles_lo`..`cycles_hi` executed cycles after the fault fired.
void ExpectSensorFault(const Watched& w, const std::string& kind, const std::string& message, int cycles_lo,
                       int cycles_hi) {
  const TargetRecord& r = ExpectOutcome(w, kind, FailureCause::kLinkLost, ExecutionStop::kBadReading);
  EXPECT_NE(r.message.find(message), std::string::npos) << r.message;
  const double fired_s = w.result.faults_fired.at(0).at_s;
  const auto after = std::count_if(w.cycle_times_s.begin(), w.cycle_times_s.end(), [&](double t) { return t > fired_s + 1e-9; });
  EXPECT_GE(after, cycles_lo);
  EXPECT_LE(after, cycles_hi);
}

// A proximity sensor that goes dead mid-carry: the reactive layer refuses to run blind, and the
// executor stops in the cycle that reads it.
TEST(FaultInjectionTest, ADeadProximitySensorStopsTheArm) {
  ExpectSensorFault(RunF(SceneWithFaults("dead", "  - {type: proximity_dead, sensor: 3, target: F, phase: manipulation, after_s: 0.5}\n")),
                    "proximity_dead", "sensor 3 reads nothing", 0, 0);
}

// A sensor stuck at 40 mm (inside its trigger: a phantom obstacle pushing the arm away) is caught
// once it has read the same for 25 periods while moving 3 cm: at the carry's speed, well within
// 2 s (100 cycles).
TEST(FaultInjectionTest, AStuckProximitySensorIsCaught) {
  ExpectSensorFault(RunF(SceneWithFaults("stuck", "  - {type: proximity_stuck, sensor: 1, value_m: 0.04, target: F, phase: manipulation, after_s: 0.5}\n")),
                    "proximity_stuck", "sensor 1 is stuck", ReactiveMotionConfig{}.stuck_periods - 1, 100);
}

// An external pull of 120 N down on the held product, three times what the 40 N pads can hold at
// F's friction, takes it out of the grasp: dropped. (At 80 N, twice the hold, a grasp can keep a
// product that turns in the pads: it then slips, as on the grasp the stereo noise model gives.)
// The hand is then empty, so the run goes on: K, owed after F, is tried from where the arm
// stopped (F, fallen on the tray beside it, may then cost K its grasp: that is K's own outcome).
TEST(FaultInjectionTest, AProductPulledOutOfTheGraspIsDroppedAndTheRunGoesOn) {
  const Watched w = RunF(SceneWithFaults("pull", "  - {type: pull, target: F, phase: manipulation, after_s: 1.0, force_n: [0, 0, -120], duration_s: 0.5}\n"), {"K"});
  ExpectOutcome(w, "pull", FailureCause::kDropped, ExecutionStop::kGraspLost);
  ASSERT_EQ(w.result.targets.size(), 2u);
  EXPECT_TRUE(w.result.stopped_early.empty()) << w.result.stopped_early;
  const TargetRecord& k = w.result.targets[1];
  EXPECT_NE(k.cause, FailureCause::kNotTried) << k.message;
  EXPECT_FALSE(k.times.empty()) << "K's turn did not run";
}

// A neighbour pushed along the tray while F is grasped (3 N for 0.2 s on C, a shopper's hand; 0.1 s
// into the approach, which timed time-optimally takes 0.45 s): the record names C as the first
// other product moved 1 cm, in the grasp, within 0.3 s of the push
// (C is 1 N of friction from still; left alone, F's turn moves nothing on the tray before the
// shelf: its press on the row's H, later, is its own outcome here).
TEST(FaultInjectionTest, ANeighbourPushedDuringTheTurnIsNamedWithThePhase) {
  const Watched w = RunF(SceneWithFaults("push", "  - {type: pull, product: C, target: F, phase: grasp, after_s: 0.1, force_n: [0, -3, 0], duration_s: 0.2}\n"));
  ExpectFiredOnce(w, "pull");
  const TargetRecord& f = TurnOfF(w);
  EXPECT_EQ(f.first_other_moved.instance, "C") << f.message;
  EXPECT_EQ(f.first_other_moved.phase, "grasp");
  EXPECT_GE(f.first_other_moved.into_phase_s, 0.1);
  EXPECT_LE(f.first_other_moved.into_phase_s, 0.4);
  EXPECT_EQ(f.first_other_moved.last_touched_by, "") << "a hand pushed C, not the robot";
  EXPECT_FALSE(f.success());
  EXPECT_NE(f.message.find("C first moved past 10.0 mm"), std::string::npos) << f.message;
  EXPECT_NE(w.result.faults_fired.at(0).detail.find("C pulled"), std::string::npos) << w.result.faults_fired.at(0).detail;
}

// The tray camera's pixels over F (its true bounding box projected, 10 px margin) dropped from
// every frame: F is not recognized, and nothing is executed.
TEST(FaultInjectionTest, DepthDroppedOverTheTargetMeansNotRecognized) {
  const WorldPaths paths = DefaultWorldPaths();
  auto world = World::Build(LoadScenario(RepositoryRoot() + "/scenes/default.yaml", paths.assets_dir), paths);
  const CameraConfig& cam = world->scenario().cameras.front();
  const Pose X_CB = LookAt(cam.position, cam.look_at).inverse();
  const CameraIntrinsics K = IntrinsicsFromFovy(cam.width, cam.height, cam.fovy_deg);
  const auto truths = TrueProductPoses(*world);
  const auto specs = TrueProductSpecs(*world);
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (size_t i = 0; i < truths.size(); ++i) {
    if (truths[i].instance != "F") continue;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p_C = X_CB * truths[i].X_BO * specs[i]->bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
      const double u = K.fx * p_C.x() / p_C.z() + K.cx, v = K.fy * p_C.y() / p_C.z() + K.cy;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
  }
  ASSERT_LT(u0, u1);
  std::ostringstream yaml;
  yaml << "  - {type: depth_dropout, target: F, region_px: [" << int(u0 - 10) << ", " << int(v0 - 10) << ", "
       << int(u1 + 10) << ", " << int(v1 + 10) << "]}\n";
  const Watched w = RunF(SceneWithFaults("dropout", yaml.str()));
  const TargetRecord& r = TurnOfF(w);
  ExpectFiredOnce(w, "depth_dropout");
  EXPECT_EQ(r.cause, FailureCause::kNotRecognized) << r.message;
  EXPECT_TRUE(r.execution.log.empty());
}

// The tray camera knocked 3 deg about its x axis after calibration: at F's 0.67 m the cloud is
// about 3.5 cm off, beyond the gripper's tolerance, and the truth says so. Either the pipeline
// still matches F, off by that much (not localized), or the shifted cloud no longer matches it
// (not recognized); never a grasp from the wrong pose.
TEST(FaultInjectionTest, AKnockedCameraMeansNotLocalizedOrNotRecognized) {
  const Watched w = RunF(SceneWithFaults("knock", "  - {type: camera_knock, target: F, rotation_deg: [3, 0, 0]}\n"));
  const TargetRecord& r = TurnOfF(w);
  ExpectFiredOnce(w, "camera_knock");
  ASSERT_TRUE(r.cause == FailureCause::kNotLocalized || r.cause == FailureCause::kNotRecognized)
      << ToString(r.cause) << ": " << r.message;
  if (r.cause == FailureCause::kNotLocalized) {
    ASSERT_TRUE(r.perceived_error.has_value());
    EXPECT_GT(r.perceived_error->trans_m, 0.02);
  }
  // The first turn moves nothing (it is an earlier attempt, which only a turn that ended before
  // motion becomes), for perception's reason; the try after the others may act on what the
  // knocked camera shows, and the judge still names perception.
  ASSERT_EQ(r.earlier_attempts.size(), 1u);
  EXPECT_TRUE(r.earlier_attempts[0].cause == FailureCause::kNotLocalized ||
              r.earlier_attempts[0].cause == FailureCause::kNotRecognized)
      << ToString(r.earlier_attempts[0].cause) << ": " << r.earlier_attempts[0].message;
}

// A random time is drawn from the seed within the planned phase: the same seed, the same time.
TEST(FaultInjectionTest, ARandomTimeIsDrawnFromTheSeed) {
  const std::string scene = SceneWithFaults("random", "  - {type: link_lost, target: F, phase: pre-grasp, after_s: random}\n");
  const Watched a = RunF(scene), b = RunF(scene);
  ExpectFiredOnce(a, "link_lost");
  ExpectFiredOnce(b, "link_lost");
  ASSERT_FALSE(a.result.faults_fired.empty() || b.result.faults_fired.empty());
  EXPECT_EQ(a.result.faults_fired[0].at_s, b.result.faults_fired[0].at_s);
  EXPECT_EQ(TurnOfF(a).cause, FailureCause::kLinkLost);
}

}  // namespace
}  // namespace restock
