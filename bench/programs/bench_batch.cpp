// bench_batch: what the batch layer costs per job, at 10, 100 and 1,000 trivial jobs.
//   store:  committing a finished job's row (SQLite WAL, synchronous=FULL), in-process;
//   batch:  a whole `restock batch run` of `restock probe` jobs, which do nothing: process start,
//           scheduling, result reading and the commit, per job.
// Usage: bench_batch [--workers W] [--max-jobs N]   (defaults 2 and 1000)

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "batch/result_store.h"
#include "bench/common/bench_output.h"
#include "bench/common/markdown_table.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Seconds to commit n job rows, one transaction each, as the batch does.
double StoreSeconds(int n, const fs::path& dir) {
  fs::remove_all(dir);
  restock::ResultStore store = restock::ResultStore::Open(dir.string(), true);
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    restock::JobRow r;
    r.job = {"probe", "", static_cast<uint64_t>(i), {}};
    r.key = restock::JobKey(r.job);
    r.id = restock::JobId(r.job, i);
    r.ordinal = i;
    r.trials.push_back({"probe", "", "", "", true, "", 0.01, "{}"});
    store.Insert(r);
  }
  return Since(t0);
}

// Seconds for a whole batch of n probe jobs.
double BatchSeconds(int n, int workers, const fs::path& dir) {
  fs::remove_all(dir);
  const std::string cmd = std::string(RESTOCK_BINARY) + " batch run --verb probe --seeds 1:" + std::to_string(n) +
                          " --workers " + std::to_string(workers) + " --out " + dir.string() + " > " +
                          (dir.string() + ".log") + " 2>&1";
  const auto t0 = Clock::now();
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "bench_batch: `%s` failed\n", cmd.c_str());
    std::exit(1);
  }
  return Since(t0);
}

// A restock process that only parses its arguments: the floor of any job's cost.
double ProcessStartSeconds(int n) {
  const std::string cmd = std::string(RESTOCK_BINARY) + " probe --help > /dev/null";
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i)
    if (std::system(cmd.c_str()) != 0) std::exit(1);
  return Since(t0) / n;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace restock;
  int workers = 2, max_jobs = 1000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--workers") workers = std::atoi(argv[i + 1]);
    else if (a == "--max-jobs") max_jobs = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_batch [--workers W] [--max-jobs N]\n");
      return 2;
    }
  }
  const fs::path tmp = fs::temp_directory_path() / "restock_bench_batch";
  fs::create_directories(tmp);
  std::ostringstream note;
  note << "a bare `restock probe --help` process: " << Fixed(1000 * ProcessStartSeconds(10), 1)
       << " ms (the floor of every job)";
  PrintBenchHeader(std::cout, "bench_batch --workers " + std::to_string(workers) + " --max-jobs " + std::to_string(max_jobs),
                   "store in " + tmp.string(), {note.str()});
  std::cout << "\n";
  MarkdownTable table{{"jobs", "store commit per job [ms]", "whole batch [s]", "batch per job [ms]", "jobs/s"}, {}};
  for (int n = 10; n <= max_jobs; n *= 10) {
    const double store_s = StoreSeconds(n, tmp / "store");
    const double batch_s = BatchSeconds(n, workers, tmp / "batch");
    table.rows.push_back({std::to_string(n), Fixed(1000 * store_s / n, 2), Fixed(batch_s, 1), Fixed(1000 * batch_s / n, 1),
                          Fixed(n / batch_s, 1)});
    std::cerr << "bench_batch: " << n << " jobs done\n";
  }
  PrintTable(std::cout, table);
  return 0;
}
