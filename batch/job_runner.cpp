#include "batch/job_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "batch/verb_results.h"
#include "core/common/expected.h"

extern char** environ;

namespace restock {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct RunningJob {
  PendingJob pending;
  std::string id, out_rel, out_abs;
  pid_t pid = -1;
  double started_at = 0;
  Clock::time_point start;
  bool timed_out = false;
};

// The child's environment: ours with OMP_NUM_THREADS set to the job's share of the machine.
std::vector<std::string> ChildEnvironment(int threads) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env.emplace_back(*e);
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  return env;
}

std::vector<char*> Pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (auto& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

int OpenLog(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowInvalid("batch: cannot write '" + path.string() + "': " + std::strerror(errno));
  return fd;
}

RunningJob Start(const PendingJob& p, const RunnerOptions& o, int threads) {
  RunningJob r;
  r.pending = p;
  r.id = JobId(p.job, p.ordinal);
  r.out_rel = "jobs/" + r.id;
  r.out_abs = (fs::path(o.batch_dir) / r.out_rel).string();
  fs::remove_all(r.out_abs);  // what a killed run of this job left
  fs::create_directories(r.out_abs);
  // Everything the child needs is built before fork: after it the child only makes system calls.
  std::vector<std::string> args = JobArguments(p.job, r.out_abs);
  args.insert(args.begin(), o.binary);
  std::vector<std::string> env = ChildEnvironment(threads);
  std::vector<char*> argv = Pointers(args), envp = Pointers(env);
  const int out = OpenLog(fs::path(r.out_abs) / "stdout.log"), err = OpenLog(fs::path(r.out_abs) / "stderr.log");
  const pid_t parent = getpid();
  const rlim_t memory = static_cast<rlim_t>(o.memory_limit_mb) << 20;
  r.started_at = UnixNow();
  r.start = Clock::now();
  const pid_t pid = fork();
  if (pid < 0) ThrowInvalid(std::string("batch: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);                    // its own group: a timeout kills it and anything it started
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // and it dies with the batch (kill -9 included)
    if (getppid() != parent) _exit(137);
    if (memory > 0) {
      const rlimit limit{memory, memory};
      setrlimit(RLIMIT_AS, &limit);
    }
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    execve(argv[0], argv.data(), envp.data());
    const char msg[] = "batch: cannot execute the restock binary\n";
    [[maybe_unused]] ssize_t n = write(STDERR_FILENO, msg, sizeof msg - 1);
    _exit(127);
  }
  setpgid(pid, pid);  // the same from this side, so a kill right after fork finds the group
  ::close(out);
  ::close(err);
  r.pid = pid;
  return r;
}

JobRow Finish(const RunningJob& r, int wait_status, const RunnerOptions& o) {
  kill(-r.pid, SIGKILL);  // anything the job left behind in its group
  JobRow row;
  row.job = r.pending.job;
  row.key = JobKey(row.job);
  row.id = r.id;
  row.ordinal = r.pending.ordinal;
  row.out_dir = r.out_rel;
  row.started_at = r.started_at;
  row.finished_at = UnixNow();
  row.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
  row.host = o.host;
  row.version = o.version;
  row.shard = o.shard;
  row.stderr_tail = FileTail((fs::path(r.out_abs) / "stderr.log").string(), 2000);
  if (WIFSIGNALED(wait_status)) row.signal = WTERMSIG(wait_status);
  if (WIFEXITED(wait_status)) row.exit_code = WEXITSTATUS(wait_status);
  if (r.timed_out || WIFSIGNALED(wait_status)) {
    row.status = r.timed_out ? JobStatus::kTimeout : JobStatus::kCrashed;
  } else {
    try {
      if (auto trials = ReadVerbTrials(row.job, r.out_abs)) {
        row.status = JobStatus::kDone;  // the verb answered, whatever its exit code
        row.trials = std::move(*trials);
      } else {
        row.status = JobStatus::kError;
      }
    } catch (const RestockError& e) {
      row.status = JobStatus::kError;
      row.stderr_tail += std::string("\nbatch: ") + e.what();
    }
  }
  if (row.status != JobStatus::kDone) row.trials = FailedTrials(row.job, row.status, row.wall_s);
  row.thumbnail = JobThumbnail(row.job, r.out_abs);
  if (!row.thumbnail.empty()) row.thumbnail = r.out_rel + "/" + row.thumbnail;
  return row;
}

}  // namespace

std::string FileTail(const std::string& path, size_t bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  const std::streamoff from = size > static_cast<std::streamoff>(bytes) ? size - static_cast<std::streamoff>(bytes) : 0;
  in.seekg(from);
  std::string tail(static_cast<size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  return tail;
}

void RunJobs(const std::vector<PendingJob>& pending, const RunnerOptions& o, ResultStore& store,
             const std::function<void(const RunnerProgress&)>& on_change) {
  if (o.workers < 1) ThrowInvalid("batch: --workers must be at least 1, got " + std::to_string(o.workers));
  if (!(o.timeout_s >= 0)) ThrowInvalid("batch: --timeout-s must be >= 0, got " + std::to_string(o.timeout_s));
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = o.threads_per_job > 0 ? o.threads_per_job : std::max(1, hardware / o.workers);
  RunnerProgress progress;
  progress.total = pending.size();
  std::vector<RunningJob> running;
  size_t next = 0;
  auto last_report = Clock::now();
  while (next < pending.size() || !running.empty()) {
    bool changed = false;
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
      for (size_t i = 0; i < running.size(); ++i) {
        if (running[i].pid != pid) continue;
        const JobRow row = Finish(running[i], status, o);
        store.Insert(row);  // committed before anything else happens: a kill now loses nothing
        progress.done += row.status == JobStatus::kDone;
        progress.failed += row.status != JobStatus::kDone;
        running.erase(running.begin() + static_cast<long>(i));
        changed = true;
        break;
      }
    }
    const auto now = Clock::now();
    for (RunningJob& r : running)
      if (o.timeout_s > 0 && !r.timed_out && std::chrono::duration<double>(now - r.start).count() > o.timeout_s) {
        kill(-r.pid, SIGKILL);
        r.timed_out = true;
      }
    while (static_cast<int>(running.size()) < o.workers && next < pending.size()) {
      running.push_back(Start(pending[next++], o, threads));
      changed = true;
    }
    progress.running = running.size();
    if (changed || now - last_report > std::chrono::seconds(1)) {
      on_change(progress);
      last_report = now;
    }
    if (!changed) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  on_change(progress);
}

}  // namespace restock
