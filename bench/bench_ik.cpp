// Prints the IK solve rate and time on random reachable poses of an arm's tip frame (the SIA5F's
// TCP by default), all from the middle of the joint ranges, as Trac-IK's own benchmark does: ours
// (Trac-IK style, core/kinematics/inverse_kinematics.h) with its attempt budget and under a 5 ms
// wall-time budget, and KDL's ChainIkSolverPos_NR_JL once (100 iterations) and with random
// restarts until the same 5 ms (Trac-IK's KDL baseline).
//   bench_ik [--poses N] [--seed S] [--arm FILE.xml --base BODY --tip FRAME] [--budget-ms T]
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/kinematics/inverse_kinematics.h"
#include "sim/scenario/repository_root.h"
#include "sim/world/chain_from_mjcf.h"
#include "sim/world/world.h"

using namespace restock;
using Clock = std::chrono::steady_clock;

namespace {

KDL::Frame ToKdl(const Pose& X) {
  const Mat3& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

// The same chain as KDL segments: a fixed segment to the first joint, then one segment per joint
// ending at the next joint's zero frame (or the tip frame).
KDL::Chain ToKdl(const SerialChain& c, int frame) {
  KDL::Chain k;
  k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(c.joints[0].X_PJ)));
  for (int i = 0; i < c.dof(); ++i) {
    const Vec3& a = c.joints[i].axis_J;
    const auto type = c.joints[i].type == ChainJoint::Type::kRevolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis;
    const Pose next = i + 1 < c.dof() ? c.joints[i + 1].X_PJ : c.frames[frame].X_JF;
    k.addSegment(KDL::Segment(KDL::Joint(KDL::Vector(0, 0, 0), KDL::Vector(a.x(), a.y(), a.z()), type), ToKdl(next)));
  }
  return k;
}

struct Row {
  std::string name;
  int solved = 0;
  std::vector<double> ms;
};

void Print(const Row& r, int n) {
  std::vector<double> t = r.ms;
  std::sort(t.begin(), t.end());
  double sum = 0;
  for (double x : t) sum += x;
  const double p95 = t.empty() ? 0 : t[std::min(t.size() - 1, static_cast<size_t>(0.95 * t.size()))];
  std::printf("| %s | %.2f%% | %.3f | %.3f |\n", r.name.c_str(), 100.0 * r.solved / n, t.empty() ? 0 : sum / t.size(), p95);
}

}  // namespace

int main(int argc, char** argv) {
  int n = 10000;
  uint64_t seed = 1;
  double budget_ms = 5;  // Trac-IK's default timeout
  std::string arm = RepositoryRoot() + "/scenes/robot/sia5f.xml", base = "base_link", tip = "tcp";
  for (int i = 1; i < argc; i += 2) {
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_ik: option %s needs a value\n", argv[i]);
      return 2;
    }
    if (!std::strcmp(argv[i], "--poses")) n = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--arm")) arm = argv[i + 1];
    else if (!std::strcmp(argv[i], "--base")) base = argv[i + 1];
    else if (!std::strcmp(argv[i], "--tip")) tip = argv[i + 1];
    else if (!std::strcmp(argv[i], "--budget-ms")) budget_ms = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "bench_ik: unknown option %s (--poses, --seed, --arm, --base, --tip, --budget-ms)\n", argv[i]);
      return 2;
    }
  }
  if (n < 1 || !(budget_ms > 0)) {
    std::fprintf(stderr, "bench_ik: --poses must be >= 1 and --budget-ms > 0\n");
    return 2;
  }
  const auto chain = LoadChainFromMjcf(arm, base, {tip});
  if (!chain.ok()) {
    std::fprintf(stderr, "bench_ik: %s\n", chain.error().message.c_str());
    return 1;
  }
  const SerialChain& c = chain.value();
  const int dof = c.dof();
  VecX mid(dof);
  KDL::JntArray lo(dof), hi(dof), kdl_seed(dof), kdl_out(dof);
  for (int i = 0; i < dof; ++i) {
    mid[i] = 0.5 * (c.joints[i].lower + c.joints[i].upper);
    lo(i) = c.joints[i].lower;
    hi(i) = c.joints[i].upper;
    kdl_seed(i) = mid[i];
  }
  const KDL::Chain kc = ToKdl(c, 0);
  KDL::ChainFkSolverPos_recursive fk(kc);
  KDL::ChainIkSolverVel_pinv vel(kc);
  KDL::ChainIkSolverPos_NR_JL kdl(kc, lo, hi, fk, vel, 100, 1e-5);

  std::mt19937_64 rng(seed);
  std::vector<Pose> targets(n);
  for (auto& X : targets) {
    VecX q(dof);
    for (int i = 0; i < dof; ++i) q[i] = c.joints[i].lower + UnitFromBits(rng()) * (c.joints[i].upper - c.joints[i].lower);
    X = ForwardKinematics(c, q, 0);
  }
  // Cross-check the two chains once: the same configuration, the same TCP pose.
  {
    KDL::Frame f;
    fk.JntToCart(kdl_seed, f);
    const Pose ours = ForwardKinematics(c, mid, 0);
    std::printf("# bench_ik --arm %s --base %s --tip %s --poses %d --seed %llu --budget-ms %g\n"
                "# %d-DOF chain, %d random reachable poses, from mid-range, %u hardware threads (one used); "
                "KDL vs ours FK at mid: %.2e m\n\n",
                arm.c_str(), base.c_str(), tip.c_str(), n, static_cast<unsigned long long>(seed), budget_ms, dof, n,
                std::thread::hardware_concurrency(), (Vec3(f.p.x(), f.p.y(), f.p.z()) - ours.translation()).norm());
  }
  const double budget_s = budget_ms / 1000;
  char timed[64], kdl_timed[64];
  std::snprintf(timed, sizeof(timed), "restock IK, speed, %g ms budget", budget_ms);
  std::snprintf(kdl_timed, sizeof(kdl_timed), "KDL NR_JL, random restarts until %g ms", budget_ms);
  std::vector<Row> rows;
  for (const char* name : {"restock IK, speed (200 attempts)", "restock IK, distance (200 attempts)",
                           static_cast<const char*>(timed), "KDL NR_JL, one call (100 iterations)",
                           static_cast<const char*>(kdl_timed)})
    rows.push_back(Row{name, 0, {}});
  auto timed_call = [](Row& row, auto&& solve) {
    const auto t0 = Clock::now();
    row.solved += solve();
    row.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  };
  std::mt19937_64 restarts(seed ^ 0x2545f4914f6cdd1dull);
  for (int k = 0; k < n; ++k) {
    for (int s = 0; s < 3; ++s) {
      IkOptions o;
      o.type = s == 1 ? IkSolveType::kDistance : IkSolveType::kSpeed;
      o.seed = seed + k;
      if (s == 2) {
        o.max_attempts = std::numeric_limits<int>::max();  // the clock alone bounds it
        o.max_time_s = budget_s;
      }
      timed_call(rows[s], [&] { return SolveIk(c, 0, targets[k], mid, o).ok(); });
    }
    const KDL::Frame goal = ToKdl(targets[k]);
    timed_call(rows[3], [&] { return kdl.CartToJnt(kdl_seed, goal, kdl_out) >= 0; });
    // Trac-IK's KDL baseline: from mid-range, then from random configurations, until the budget.
    timed_call(rows[4], [&] {
      const auto t0 = Clock::now();
      KDL::JntArray start = kdl_seed;
      while (std::chrono::duration<double>(Clock::now() - t0).count() < budget_s) {
        if (kdl.CartToJnt(start, goal, kdl_out) >= 0) return true;
        for (int i = 0; i < dof; ++i) start(i) = lo(i) + UnitFromBits(restarts()) * (hi(i) - lo(i));
      }
      return false;
    });
  }
  std::printf("| solver | solved | mean [ms] | p95 [ms] |\n|---|---|---|---|\n");
  for (const auto& r : rows) Print(r, n);
  return 0;
}
