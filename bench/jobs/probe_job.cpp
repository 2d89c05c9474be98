#include "bench/jobs/probe_job.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "batch/result_json.h"
#include "core/common/expected.h"
#include "core/viz/picture.h"

namespace restock {
namespace {

// SplitMix64's finaliser: a seed's uniform number in [0, 1), the same on every machine.
double SeedUniform(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

}  // namespace

void RunProbeJob(const ProbeJobOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (const char* log = std::getenv("RESTOCK_PROBE_LOG"))  // tests count the starts of each job
    std::ofstream(log, std::ios::app) << "start " << o.seed << " " << getpid() << "\n";
  std::this_thread::sleep_for(std::chrono::duration<double>(o.sleep_s));
  if (o.behaviour == "segv") std::raise(SIGSEGV);
  if (o.behaviour == "abort") std::abort();
  if (o.behaviour == "hang")
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  if (o.behaviour == "error") ThrowInvalid("probe: failing on request (--behaviour error)");
  if (o.behaviour == "oom") {
    std::vector<std::unique_ptr<char[]>> blocks;
    for (size_t mb = 0; mb < o.memory_mb; mb += 64) {
      blocks.emplace_back(new char[64 << 20]);
      std::fill_n(blocks.back().get(), 64 << 20, 1);  // touched, so it is really used
    }
    ThrowInvalid("probe: allocated " + std::to_string(o.memory_mb) + " MB without running out");
  }
  const bool success = SeedUniform(o.seed) < o.success_rate;
  nlohmann::json trial = {{"target", o.target}, {"success", success}, {"cause", success ? "" : "unlucky"},
                          {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  std::filesystem::create_directories(o.out);
  // A picture, so reports show a probe's thumbnail as they would a real job's.
  Image picture(240, 135, success ? Rgb{40, 140, 70} : Rgb{190, 50, 40});
  DrawText(picture, 12, 12, "probe seed " + std::to_string(o.seed), {255, 255, 255}, 2);
  DrawText(picture, 12, 40, success ? "success" : "failure", {255, 255, 255}, 3);
  const Status written = WritePng(picture, (std::filesystem::path(o.out) / "probe.png").string());
  if (!written.ok()) throw RestockError(written.error());
  WriteResultJson(std::filesystem::path(o.out) / "result.json", nlohmann::json{{"trials", {trial}}});
}

}  // namespace restock
