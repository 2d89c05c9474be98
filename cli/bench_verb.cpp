// `restock bench`: the benchmarks that print the paper's tables for our world (bench/). Each
// subcommand parses its options and runs its benchmark.
#include <memory>

#include "bench/grasp_bench.h"
#include "bench/link_bench.h"
#include "bench/planning_bench.h"
#include "bench/reactive_bench.h"
#include "bench/recognition_bench.h"
#include "bench/task_bench.h"
#include "cli/common_options.h"
#include "cli/verbs.h"

namespace restock {
namespace {

void AddRecognition(CLI::App* bench) {
  auto opt = std::make_shared<RecognitionBenchOptions>();
  auto* rec = bench->add_subcommand("recognition", "Recognition and localization rates, confusion matrices and times "
                                                   "(paper, Tables 1-3, 8, 9)");
  rec->add_option("--set", opt->set, "Object set: 1 or 2")->required()->check(CLI::IsMember({1, 2}));
  rec->add_option("--scenes", opt->scenes, "Number of scenes (default: 50 for set 1, 20 for set 2)")->check(CLI::PositiveNumber);
  rec->add_option("--seed", opt->seed, "First scene seed; scenes use S .. S+N-1 (default 1)");
  AddThreadsOption(rec);
  rec->add_option("--method", opt->method, "paper | fast | vfh (global SoA baseline) | local (local SoA baseline) | "
                                           "both (paper and fast) | all (the four side by side; default fast)")
      ->check(CLI::IsMember({"paper", "fast", "vfh", "local", "both", "all"}));
  rec->add_option("--scenario", opt->scenario, "Scene template (default: scenes/bench_set<N>.yaml; the robustness "
                                                "cases of Tables 4-6: scenes/robust_{occlusion,distractor,all}.yaml)")
      ->check(CLI::ExistingFile);
  rec->add_option("--config", opt->config, "Pipeline parameters YAML")->check(CLI::ExistingFile);
  rec->add_flag("--present-only", opt->present_only, "Ask only for the products on the tray (the paper's protocol; "
                                                     "no absent-target trials)");
  rec->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  rec->add_option("--out", opt->out, "Folder for the confusion-matrix heatmaps (PNG), the trials (JSONL) and store.sqlite (the batch store's format, for restock regress and report)");
  rec->callback([opt] { RunRecognitionBench(*opt); });
}

void AddPlanning(CLI::App* bench) {
  auto opt = std::make_shared<PlanningBenchOptions>();
  auto* verb = bench->add_subcommand("planning", "Planner success, time, path length, smoothness and clearance on "
                                                 "five task scenarios (paper, Figure 17a)");
  verb->add_option("--trials", opt->trials, "Trials per scenario (default 50, as the paper)")->check(CLI::PositiveNumber);
  verb->add_option("--seed", opt->seed, "First scene seed (default 1); seeds whose scene has no feasible task are skipped");
  AddThreadsOption(verb);
  verb->add_option("--scenario", opt->scenario, "Scene template (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--planners", opt->planners, "Planners to run (default: STOMP and the eleven OMPL planners)")
      ->delimiter(',');
  verb->add_option("--budgets", opt->budgets_s,
                   "Wall-time budgets [s] success is reported at (default 0.1,0.25,0.5,1,2,5); every planner runs "
                   "with the largest")
      ->delimiter(',');
  verb->add_option("--margin", opt->margin_m, "Clearance every planner's states keep and the judge asks [m] (default 0.005)");
  verb->add_flag("--no-starting-paths{false}", opt->starting_paths,
                 "Only the straight joint line (STOMP's own initial trajectory) as a starting path, for every planner");
  verb->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl, success_rates.png and ompl_benchmark.log");
  verb->callback([opt] { RunPlanningBench(*opt); });
}

void AddGrasp(CLI::App* bench) {
  auto opt = std::make_shared<GraspBenchOptions>();
  auto* verb = bench->add_subcommand("grasp", "Slipping control against static, constant-minimum and maximum grasp "
                                              "forces on the same lift, carry and disturbance trials (section 4)");
  verb->add_option("--products", opt->products, "Products to grasp (default E,F,I,K, the paper's)")->delimiter(',');
  verb->add_option("--trials", opt->trials, "Trials per product (default 10)")->check(CLI::PositiveNumber);
  verb->add_option("--seed", opt->seed, "First trial seed (default 1); seeds without a feasible task are skipped");
  AddThreadsOption(verb);
  verb->add_option("--pulses", opt->pulses, "Disturbance pulses per trial (default 3)")->check(CLI::NonNegativeNumber);
  verb->add_option("--scenario", opt->scenario, "Trial scene (default: scenes/bench_grasp.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl, lift_forces.png, disturbance_forces.png, slip.png");
  verb->callback([opt] { RunGraspBench(*opt); });
}

void AddReactive(CLI::App* bench) {
  auto opt = std::make_shared<ReactiveBenchOptions>();
  auto* verb = bench->add_subcommand("reactive", "The proximity layer on and off on placements beside stock the map "
                                                 "misses (section 3.4, Figures 22-23)");
  verb->add_option("--trials", opt->trials, "Trials (default 50)")->check(CLI::PositiveNumber);
  verb->add_option("--seed", opt->seed, "First trial seed (default 1); seeds without a plan are skipped");
  AddThreadsOption(verb);
  verb->add_option("--scenario", opt->scenario, "Trial scene (default: scenes/bench_reactive.yaml)")
      ->check(CLI::ExistingFile);
  verb->add_option("--json", opt->json, "Write the results as one JSON object to this file");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl, distances.png and joints.png");
  verb->callback([opt] { RunReactiveBench(*opt); });
}

void AddTask(CLI::App* bench) {
  auto opt = std::make_shared<TaskBenchOptions>();
  auto* verb = bench->add_subcommand("task", "The whole task on seeded scenes: Table 10's success and causes per "
                                             "target, wall time per placement");
  verb->add_option("--scenario", opt->scenario, "Scene (default: scenes/bench_task.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--targets", opt->targets, "Tray labels in order, comma-separated (default E,F,I,K)");
  verb->add_option("--scenes", opt->scenes, "Seeded scenes (default 20)");
  verb->add_option("--seed", opt->seed, "First scene's seed (default 1)");
  AddThreadsOption(verb, &opt->threads);
  AddPlanningBudgetOptions(verb, &opt->planning_budget);
  AddCarryTiltOption(verb, &opt->carry_tilt_deg);
  verb->add_option("--backend", opt->backend, "sim (default) or remote://HOST:PORT: a served cell (restock serve --seed S) with --scenes 1 --seed S");
  verb->add_option("--json", opt->json, "Write the summary as JSON");
  verb->add_option("--out", opt->out, "Folder for runs.jsonl (every target's record as it finishes) and store.sqlite (the batch store's "
                                    "format, for restock regress and report)");
  verb->add_option("--workers", opt->workers, "Run the scenes as a batch of `restock run` jobs in --out, this many at once (each "
                                              "on one thread); the same command on the same folder resumes a killed run")
      ->check(CLI::Range(1, 1024));
  verb->add_option("--job-timeout-s", opt->job_timeout_s, "With --workers: a scene's wall-time limit; a scene over it fails "
                                                          "every target (default: none)")
      ->check(CLI::NonNegativeNumber);
  verb->callback([opt] { RunTaskBench(*opt); });
}

void AddLink(CLI::App* bench) {
  auto opt = std::make_shared<LinkBenchOptions>();
  auto* verb = bench->add_subcommand("link", "The whole task over the remote link on loopback against added latency: "
                                             "success and agreement with the in-process run");
  verb->add_option("--scenario", opt->scenario, "Scene (default: scenes/default.yaml)")->check(CLI::ExistingFile);
  verb->add_option("--targets", opt->targets, "Tray labels in order, comma-separated (default F)");
  verb->add_option("--seed", opt->seed, "First seed (default 1)");
  verb->add_option("--seeds", opt->seeds, "How many seeds (default 20)");
  verb->add_option("--latency-ms", opt->latencies_ms, "Added one-way latencies, comma-separated (default 0,10,20,50; 0: direct)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  verb->add_option("--jitter-ms", opt->jitter_ms, "Uniform jitter on top of each non-zero latency (default 5)")->check(CLI::NonNegativeNumber);
  verb->add_option("--loss", opt->loss, "Probability a message waits a 200 ms retransmission (default 0)")->check(CLI::Range(0.0, 1.0));
  AddPlanningBudgetOptions(verb, &opt->planning_budget);
  verb->add_option("--out", opt->out, "Folder for runs.jsonl (as runs finish), link.json and each link run's logs (link_seedS_Lms.log)");
  verb->callback([opt] { RunLinkBench(*opt); });
}

}  // namespace

void AddBenchVerb(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks that print the paper's tables for our world");
  bench->require_subcommand(1);
  AddRecognition(bench);
  AddPlanning(bench);
  AddGrasp(bench);
  AddReactive(bench);
  AddTask(bench);
  AddLink(bench);
}

}  // namespace restock
