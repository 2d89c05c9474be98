// `restock probe`: its options, for bench/jobs/probe_job.h, which does the work.
#include <memory>

#include "bench/jobs/probe_job.h"
#include "cli/verbs.h"

namespace restock {

void AddProbeVerb(CLI::App& app) {
  auto o = std::make_shared<ProbeJobOptions>();
  auto* verb = app.add_subcommand("probe", "A trivial job for testing and sizing the batch layer: sleeps, then "
                                           "succeeds or fails by its seed, or misbehaves on request");
  verb->add_option("--seed", o->seed, "The job's seed: success when its uniform draw is below --success-rate");
  verb->add_option("--behaviour", o->behaviour, "ok (default) | segv | abort | oom | hang | error")
      ->check(CLI::IsMember({"ok", "segv", "abort", "oom", "hang", "error"}));
  verb->add_option("--sleep-s", o->sleep_s, "Seconds to sleep first (default 0)")->check(CLI::Range(0.0, 3600.0));
  verb->add_option("--success-rate", o->success_rate, "Chance of success over seeds (default 1)")
      ->check(CLI::Range(0.0, 1.0));
  verb->add_option("--target", o->target, "The trial's target label (default probe)");
  verb->add_option("--memory-mb", o->memory_mb, "With oom: megabytes to allocate (default 4096)")
      ->check(CLI::Range(size_t{64}, size_t{1} << 20));
  verb->add_option("--out", o->out, "Folder for result.json")->required();
  verb->callback([o] { RunProbeJob(*o); });
}

}  // namespace restock
