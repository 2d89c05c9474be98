// `restock probe`'s job: a trivial job for testing and sizing the batch layer. It sleeps, then
// succeeds or fails by its seed, or crashes, aborts, runs out of memory, hangs or errors on
// request, and writes a result.json in the shape batch/verb_results.cpp reads, with a picture.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace restock {

/// What `restock probe` parses.
struct ProbeJobOptions {
  uint64_t seed = 0;
  std::string behaviour = "ok";  // ok | segv | abort | oom | hang | error
  double sleep_s = 0;
  double success_rate = 1;
  std::string target = "probe";
  size_t memory_mb = 4096;  // with oom
  std::string out;
};

/// Behaves as asked; on success or an ordinary failure, writes result.json and probe.png.
void RunProbeJob(const ProbeJobOptions& options);

}  // namespace restock
