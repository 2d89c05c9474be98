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
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/common/bench_output.h"
#include "bench/common/markdown_table.h"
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

// The solver's row: its solve rate over n poses, its mean and p95 time.
std::vector<std::string> TableRow(const Row& r, int n) {
  std::vector<double> t = r.ms;
  std::sort(t.begin(), t.end());
  double sum = 0;
  for (double x : t) sum += x;
  const double p95 = t.empty() ? 0 : t[std::min(t.size() - 1, static_cast<size_t>(0.95 * t.size()))];
  return {r.name, Percent(double(r.solved) / n, 2), Fixed(t.empty() ? 0 : sum / t.size(), 3), Fixed(p95, 3)};
}

struct IkBenchOptions {
  int poses = 10000;
  uint64_t seed = 1;
  double budget_ms = 5;  // Trac-IK's default timeout
  std::string arm = RepositoryRoot() + "/scenes/robot/sia5f.xml", base = "base_link", tip = "tcp";
};

// The options, or the message that refuses them.
std::optional<IkBenchOptions> ParseOptions(int argc, char** argv, std::string* why) {
  IkBenchOptions o;
  for (int i = 1; i < argc; i += 2) {
    if (i + 1 >= argc) return *why = std::string("option ") + argv[i] + " needs a value", std::nullopt;
    if (!std::strcmp(argv[i], "--poses")) o.poses = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) o.seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--arm")) o.arm = argv[i + 1];
    else if (!std::strcmp(argv[i], "--base")) o.base = argv[i + 1];
    else if (!std::strcmp(argv[i], "--tip")) o.tip = argv[i + 1];
    else if (!std::strcmp(argv[i], "--budget-ms")) o.budget_ms = std::atof(argv[i + 1]);
    else return *why = std::string("unknown option ") + argv[i] + " (--poses, --seed, --arm, --base, --tip, --budget-ms)", std::nullopt;
  }
  if (o.poses < 1 || !(o.budget_ms > 0)) return *why = "--poses must be >= 1 and --budget-ms > 0", std::nullopt;
  return o;
}

// Poses of the tip at configurations drawn uniformly within the joint limits: all reachable.
std::vector<Pose> RandomReachablePoses(const SerialChain& c, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Pose> targets(n);
  for (auto& X : targets) {
    VecX q(c.dof());
    for (int i = 0; i < c.dof(); ++i) q[i] = c.joints[i].lower + UnitFromBits(rng()) * (c.joints[i].upper - c.joints[i].lower);
    X = ForwardKinematics(c, q, 0);
  }
  return targets;
}

// KDL's Newton-Raphson solver with joint limits on the same chain, and what it starts from.
struct KdlSolver {
  explicit KdlSolver(const SerialChain& c)
      : chain(ToKdl(c, 0)), lo(c.dof()), hi(c.dof()), mid(c.dof()), out(c.dof()), fk(chain), vel(chain),
        ik(chain, Limits(c, true), Limits(c, false), fk, vel, 100, 1e-5) {
    lo = Limits(c, true);
    hi = Limits(c, false);
    for (int i = 0; i < c.dof(); ++i) mid(i) = 0.5 * (lo(i) + hi(i));
  }
  static KDL::JntArray Limits(const SerialChain& c, bool lower) {
    KDL::JntArray a(c.dof());
    for (int i = 0; i < c.dof(); ++i) a(i) = lower ? c.joints[i].lower : c.joints[i].upper;
    return a;
  }
  KDL::Chain chain;
  KDL::JntArray lo, hi, mid, out;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainIkSolverVel_pinv vel;
  KDL::ChainIkSolverPos_NR_JL ik;
};

// Each solver on every pose, timed one call at a time.
std::vector<Row> RunSolvers(const SerialChain& c, const std::vector<Pose>& targets, KdlSolver& kdl,
                            const IkBenchOptions& opt) {
  const double budget_s = opt.budget_ms / 1000;
  std::ostringstream ms;
  ms << opt.budget_ms << " ms";
  std::vector<Row> rows;
  for (const std::string& name : {std::string("restock IK, speed (200 attempts)"), std::string("restock IK, distance (200 attempts)"),
                                  "restock IK, speed, " + ms.str() + " budget",
                                  std::string("KDL NR_JL, one call (100 iterations)"),
                                  "KDL NR_JL, random restarts until " + ms.str()})
    rows.push_back(Row{name, 0, {}});
  auto timed_call = [](Row& row, auto&& solve) {
    const auto t0 = Clock::now();
    row.solved += solve();
    row.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  };
  VecX mid(c.dof());
  for (int i = 0; i < c.dof(); ++i) mid[i] = kdl.mid(i);
  std::mt19937_64 restarts(opt.seed ^ 0x2545f4914f6cdd1dull);
  for (size_t k = 0; k < targets.size(); ++k) {
    for (int s = 0; s < 3; ++s) {
      IkOptions o;
      o.type = s == 1 ? IkSolveType::kDistance : IkSolveType::kSpeed;
      o.seed = opt.seed + k;
      if (s == 2) {
        o.max_attempts = std::numeric_limits<int>::max();  // the clock alone bounds it
        o.max_time_s = budget_s;
      }
      timed_call(rows[s], [&] { return SolveIk(c, 0, targets[k], mid, o).ok(); });
    }
    const KDL::Frame goal = ToKdl(targets[k]);
    timed_call(rows[3], [&] { return kdl.ik.CartToJnt(kdl.mid, goal, kdl.out) >= 0; });
    // Trac-IK's KDL baseline: from mid-range, then from random configurations, until the budget.
    timed_call(rows[4], [&] {
      const auto t0 = Clock::now();
      KDL::JntArray start = kdl.mid;
      while (std::chrono::duration<double>(Clock::now() - t0).count() < budget_s) {
        if (kdl.ik.CartToJnt(start, goal, kdl.out) >= 0) return true;
        for (int i = 0; i < c.dof(); ++i) start(i) = kdl.lo(i) + UnitFromBits(restarts()) * (kdl.hi(i) - kdl.lo(i));
      }
      return false;
    });
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  std::string why;
  const std::optional<IkBenchOptions> opt = ParseOptions(argc, argv, &why);
  if (!opt) {
    std::fprintf(stderr, "bench_ik: %s\n", why.c_str());
    return 2;
  }
  const auto chain = LoadChainFromMjcf(opt->arm, opt->base, {opt->tip});
  if (!chain.ok()) {
    std::fprintf(stderr, "bench_ik: %s\n", chain.error().message.c_str());
    return 1;
  }
  const SerialChain& c = chain.value();
  KdlSolver kdl(c);
  const std::vector<Pose> targets = RandomReachablePoses(c, opt->poses, opt->seed);
  // Cross-check the two chains once: the same configuration, the same TCP pose.
  KDL::Frame f;
  kdl.fk.JntToCart(kdl.mid, f);
  VecX mid(c.dof());
  for (int i = 0; i < c.dof(); ++i) mid[i] = kdl.mid(i);
  const double fk_gap_m = (Vec3(f.p.x(), f.p.y(), f.p.z()) - ForwardKinematics(c, mid, 0).translation()).norm();
  char check[160];
  std::snprintf(check, sizeof(check), "%d-DOF chain, %d random reachable poses, from mid-range, one thread; "
                "KDL vs ours FK at mid: %.2e m", c.dof(), opt->poses, fk_gap_m);
  std::ostringstream command;
  command << "bench_ik --arm " << opt->arm << " --base " << opt->base << " --tip " << opt->tip << " --poses "
          << opt->poses << " --seed " << opt->seed << " --budget-ms " << opt->budget_ms;
  PrintBenchHeader(std::cout, command.str(), check);
  std::cout << "\n";
  MarkdownTable table{{"solver", "solved", "mean [ms]", "p95 [ms]"}, {}};
  for (const Row& r : RunSolvers(c, targets, kdl, *opt)) table.rows.push_back(TableRow(r, opt->poses));
  PrintTable(std::cout, table);
  return 0;
}
