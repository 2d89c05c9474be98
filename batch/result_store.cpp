#include "batch/result_store.h"

#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "core/common/expected.h"
#include "core/common/printable.h"

namespace restock {
namespace {

constexpr int kSchemaVersion = 1;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS jobs(
  key TEXT PRIMARY KEY, id TEXT NOT NULL, ordinal INTEGER NOT NULL,
  verb TEXT NOT NULL, scenario TEXT NOT NULL, seed INTEGER NOT NULL, options TEXT NOT NULL,
  status TEXT NOT NULL, exit_code INTEGER NOT NULL, signal INTEGER NOT NULL, stderr_tail TEXT NOT NULL,
  out_dir TEXT NOT NULL, thumbnail TEXT NOT NULL,
  started_at REAL NOT NULL, finished_at REAL NOT NULL, wall_s REAL NOT NULL,
  host TEXT NOT NULL, version TEXT NOT NULL, shard INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS trials(
  job_key TEXT NOT NULL REFERENCES jobs(key), idx INTEGER NOT NULL,
  target TEXT NOT NULL, planner TEXT NOT NULL, controller TEXT NOT NULL, method TEXT NOT NULL,
  success INTEGER NOT NULL, cause TEXT NOT NULL, wall_s REAL NOT NULL, metrics TEXT NOT NULL,
  PRIMARY KEY(job_key, idx));
)sql";

// SQLite's message may quote bytes of a corrupt file: they are shown printable.
[[noreturn]] void Fail(const std::string& path, sqlite3* db, const std::string& what) {
  throw RestockError(MakeError(ErrorCode::kUnavailable,
                               "batch store '" + path + "': " + what + ": " +
                                   Printable(db ? sqlite3_errmsg(db) : "no connection", 200)));
}

// One prepared statement, finalized when it goes out of scope.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const std::string& sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) Fail(path, db, "preparing " + sql);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, const std::string& v) {
    Check(sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& Bind(int i, double v) { Check(sqlite3_bind_double(stmt_, i, v)); return *this; }
  Statement& Bind(int i, int64_t v) { Check(sqlite3_bind_int64(stmt_, i, v)); return *this; }
  /// Steps once: true while a row is ready.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(path_, db_, "a statement failed");
  }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(stmt_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double Real(int c) const { return sqlite3_column_double(stmt_, c); }
  int64_t Int(int c) const { return sqlite3_column_int64(stmt_, c); }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) Fail(path_, db_, "binding a value");
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

const char* ToString(JobStatus s) {
  switch (s) {
    case JobStatus::kDone: return "done";
    case JobStatus::kError: return "error";
    case JobStatus::kCrashed: return "crashed";
    case JobStatus::kTimeout: return "timeout";
  }
  return "?";
}

JobStatus JobStatusFromString(const std::string& s) {
  for (JobStatus v : {JobStatus::kDone, JobStatus::kError, JobStatus::kCrashed, JobStatus::kTimeout})
    if (s == ToString(v)) return v;
  throw RestockError(MakeError(ErrorCode::kParseError, "batch store: unknown job status '" + s + "'"));
}

std::string StorePath(const std::string& dir) { return (std::filesystem::path(dir) / "store.sqlite").string(); }

void ResultStore::Closer::operator()(sqlite3* db) const { sqlite3_close(db); }

ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;
ResultStore::~ResultStore() = default;

ResultStore ResultStore::Open(const std::string& dir, bool create) {
  ResultStore store;
  store.path_ = StorePath(dir);
  if (!create && !std::filesystem::is_regular_file(store.path_))
    throw RestockError(MakeError(ErrorCode::kNotFound, "'" + dir + "' holds no batch store (no store.sqlite)"));
  if (create) std::filesystem::create_directories(dir);
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  const int rc = sqlite3_open_v2(store.path_.c_str(), &db, flags, nullptr);
  store.db_.reset(db);
  if (rc != SQLITE_OK) Fail(store.path_, db, "cannot open");
  sqlite3_busy_timeout(db, 10000);  // readers and the writer wait for each other's moments
  // WAL: readers never block the writer; FULL: a committed job survives even a power cut.
  store.Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
  try {
    store.Exec(kSchema);
  } catch (const RestockError& e) {
    throw RestockError(MakeError(ErrorCode::kParseError, std::string(e.what()) + " (not a restock batch store?)"));
  }
  const auto version = store.Meta("schema_version");
  if (!version) {
    store.SetMeta("schema_version", std::to_string(kSchemaVersion));
  } else if (*version != std::to_string(kSchemaVersion)) {
    throw RestockError(MakeError(ErrorCode::kParseError, "batch store '" + store.path_ + "' has schema version " +
                                                             *version + "; this restock reads version " +
                                                             std::to_string(kSchemaVersion)));
  }
  return store;
}

void ResultStore::Exec(const std::string& sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string what = message ? message : "unknown";
    sqlite3_free(message);
    throw RestockError(MakeError(ErrorCode::kUnavailable, "batch store '" + path_ + "': " + what));
  }
}

std::optional<std::string> ResultStore::Meta(const std::string& key) const {
  Statement s(db_.get(), path_, "SELECT value FROM meta WHERE key = ?");
  s.Bind(1, key);
  if (!s.Step()) return std::nullopt;
  return s.Text(0);
}

void ResultStore::SetMeta(const std::string& key, const std::string& value) {
  Statement s(db_.get(), path_, "INSERT INTO meta(key, value) VALUES(?, ?) ON CONFLICT(key) DO UPDATE SET value = excluded.value");
  s.Bind(1, key).Bind(2, value);
  s.Step();
}

std::optional<std::vector<Job>> ResultStore::Jobs() const {
  const auto text = Meta("jobs");
  if (!text) return std::nullopt;
  return JobsFromJson(*text, path_);
}

void ResultStore::SetJobs(const std::vector<Job>& jobs) { SetMeta("jobs", JobsToJson(jobs)); }

bool ResultStore::InsertRow(const JobRow& row, bool ignore_existing) {
  Exec("BEGIN IMMEDIATE");
  try {
    {
      Statement exists(db_.get(), path_, "SELECT 1 FROM jobs WHERE key = ?");
      exists.Bind(1, row.key);
      if (exists.Step()) {
        if (!ignore_existing)
          throw RestockError(MakeError(ErrorCode::kInternal, "batch store '" + path_ + "': job '" + row.id +
                                                                 "' is recorded already; a job is never recorded twice"));
        Exec("ROLLBACK");
        return false;
      }
    }
    Statement job(db_.get(), path_,
                  "INSERT INTO jobs VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    nlohmann::json options = row.job.options;
    job.Bind(1, row.key).Bind(2, row.id).Bind(3, static_cast<int64_t>(row.ordinal)).Bind(4, row.job.verb)
        .Bind(5, row.job.scenario).Bind(6, static_cast<int64_t>(row.job.seed)).Bind(7, options.dump())
        .Bind(8, std::string(ToString(row.status))).Bind(9, static_cast<int64_t>(row.exit_code))
        .Bind(10, static_cast<int64_t>(row.signal)).Bind(11, row.stderr_tail).Bind(12, row.out_dir)
        .Bind(13, row.thumbnail).Bind(14, row.started_at).Bind(15, row.finished_at).Bind(16, row.wall_s)
        .Bind(17, row.host).Bind(18, row.version).Bind(19, static_cast<int64_t>(row.shard));
    job.Step();
    for (size_t i = 0; i < row.trials.size(); ++i) {
      const TrialRow& t = row.trials[i];
      Statement trial(db_.get(), path_, "INSERT INTO trials VALUES(?,?,?,?,?,?,?,?,?,?)");
      trial.Bind(1, row.key).Bind(2, static_cast<int64_t>(i)).Bind(3, t.target).Bind(4, t.planner)
          .Bind(5, t.controller).Bind(6, t.method).Bind(7, static_cast<int64_t>(t.success)).Bind(8, t.cause)
          .Bind(9, t.wall_s).Bind(10, t.metrics);
      trial.Step();
    }
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return true;
}

void ResultStore::Insert(const JobRow& row) { InsertRow(row, false); }
bool ResultStore::InsertIfNew(const JobRow& row) { return InsertRow(row, true); }

std::vector<std::string> ResultStore::FinishedKeys() const {
  Statement s(db_.get(), path_, "SELECT key FROM jobs");
  std::vector<std::string> keys;
  while (s.Step()) keys.push_back(s.Text(0));
  return keys;
}

size_t ResultStore::JobCount() const {
  Statement s(db_.get(), path_, "SELECT COUNT(*) FROM jobs");
  s.Step();
  return static_cast<size_t>(s.Int(0));
}

std::vector<JobRow> ResultStore::AllJobs() const {
  std::vector<JobRow> rows;
  {
    Statement s(db_.get(), path_,
                "SELECT key, id, ordinal, verb, scenario, seed, options, status, exit_code, signal, stderr_tail, "
                "out_dir, thumbnail, started_at, finished_at, wall_s, host, version, shard FROM jobs ORDER BY ordinal, key");
    while (s.Step()) {
      JobRow r;
      r.key = s.Text(0);
      r.id = s.Text(1);
      r.ordinal = static_cast<size_t>(s.Int(2));
      r.job.verb = s.Text(3);
      r.job.scenario = s.Text(4);
      r.job.seed = static_cast<uint64_t>(s.Int(5));
      try {
        r.job.options = nlohmann::json::parse(s.Text(6)).get<std::map<std::string, std::string>>();
      } catch (const nlohmann::json::exception& e) {
        throw RestockError(MakeError(ErrorCode::kParseError, "batch store '" + path_ + "': job '" + r.id +
                                                                 "' has malformed options: " + e.what()));
      }
      r.status = JobStatusFromString(s.Text(7));
      r.exit_code = static_cast<int>(s.Int(8));
      r.signal = static_cast<int>(s.Int(9));
      r.stderr_tail = s.Text(10);
      r.out_dir = s.Text(11);
      r.thumbnail = s.Text(12);
      r.started_at = s.Real(13);
      r.finished_at = s.Real(14);
      r.wall_s = s.Real(15);
      r.host = s.Text(16);
      r.version = s.Text(17);
      r.shard = static_cast<int>(s.Int(18));
      rows.push_back(std::move(r));
    }
  }
  std::map<std::string, size_t> at;
  for (size_t i = 0; i < rows.size(); ++i) at[rows[i].key] = i;
  Statement t(db_.get(), path_,
              "SELECT job_key, target, planner, controller, method, success, cause, wall_s, metrics FROM trials "
              "ORDER BY job_key, idx");
  while (t.Step()) {
    const auto row = at.find(t.Text(0));
    if (row == at.end()) continue;  // the foreign key forbids it; never index past the jobs
    rows[row->second].trials.push_back({t.Text(1), t.Text(2), t.Text(3), t.Text(4), t.Int(5) != 0, t.Text(6),
                                        t.Real(7), t.Text(8)});
  }
  return rows;
}

}  // namespace restock
