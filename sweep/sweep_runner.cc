#include "sweep/sweep_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <new>

#include "core/input_error.h"
#include "core/task_assets.h"
#include "scoring/trial_scorer.h"
#include "sweep/results_file.h"
#include "trial/judged_trial.h"

namespace ihm::sweep {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

std::string OutcomeTally::Text() const {
  std::string text;
  for (int k = 0; k < kOutcomeCount; ++k) {
    if (count[static_cast<std::size_t>(k)] == 0) continue;
    text += (text.empty() ? "" : ", ") + std::to_string(count[static_cast<std::size_t>(k)]) + " " +
            OutcomeName(static_cast<Outcome>(k));
  }
  return text.empty() ? "none" : text;
}

namespace {

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// Progress: done/total, trials per second, ETA, outcomes; a bar on a terminal, lines otherwise.
class Progress {
 public:
  Progress(const RunnerOptions& options, int total, int done)
      : options_(options), total_(total), done_(done) {}

  void TrialDone(Outcome outcome) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    ++ran_;
    outcomes_.Add(outcome);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (options_.progress_bar || done_ == total_ || elapsed - last_line_s_ >= 10.0) {
      Print(elapsed);
      last_line_s_ = elapsed;
    }
  }

  void Finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (options_.progress != nullptr && options_.progress_bar) std::fputc('\n', options_.progress);
  }

 private:
  void Print(double elapsed) {
    if (options_.progress == nullptr) return;
    const double rate = elapsed > 0 ? ran_ / elapsed : 0.0;
    const double eta = rate > 0 ? (total_ - done_) / rate : NAN;
    char stats[256];
    std::snprintf(stats, sizeof stats, "%d/%d trials  %.2f trials/s  ETA %s  %s", done_, total_,
                  rate, Duration(eta).c_str(), outcomes_.Text().c_str());
    if (options_.progress_bar) {
      constexpr int kWidth = 30;
      const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
      std::string bar(static_cast<std::size_t>(filled), '=');
      bar.resize(kWidth, ' ');
      std::fprintf(options_.progress, "\r[%s] %s ", bar.c_str(), stats);
    } else {
      std::fprintf(options_.progress, "sweep: %s\n", stats);
    }
    std::fflush(options_.progress);
  }

  const RunnerOptions& options_;
  const int total_;
  int done_;
  int ran_ = 0;
  OutcomeTally outcomes_;
  double last_line_s_ = -1e9;
  Clock::time_point start_ = Clock::now();
  std::mutex mutex_;
};

// A record's "sweep" member: the trial's id, its place in the canonical order, its variation.
nlohmann::ordered_json SweepMember(const PlannedTrial& p) {
  nlohmann::ordered_json vary = nlohmann::ordered_json::object();
  for (const auto& [key, value] : p.vary) vary[key] = value;
  return {{"id", p.id}, {"index", p.index}, {"vary", vary}};
}

TrialRecord FailedTrial(const PlannedTrial& p, const Task& task, const Scene& scene,
                        const std::string& why) {
  TrialRecord r;
  r.task = task.name;
  r.scene = scene.file.generic_string();
  r.strategy_name = p.strategy.name;
  r.strategy_params = p.strategy.params;
  r.engine = EngineName(scene.engine);
  r.seed = p.options.seed;
  r.trial = p.options.trial;
  r.outcome = Outcome::kError;
  r.cause = why;
  return r;
}

// What a worker process tells the sweep, one fixed-size message per write(): atomic on a pipe.
struct WorkerMessage {
  enum Kind : char { kStarted = 'S', kDone = 'D', kFatal = 'F' } kind = kDone;
  int pid = 0;
  int index = -1;  // into the pending list
  Outcome outcome = Outcome::kError;
  long long trial_ns = 0;
  long long machinery_ns = 0;
  char text[256] = {};
};
static_assert(sizeof(WorkerMessage) <= PIPE_BUF);
static_assert(std::atomic<long long>::is_always_lock_free,
              "the shared counter must be address-free");

void Send(int fd, const WorkerMessage& m) {
  while (::write(fd, &m, sizeof m) < 0 && errno == EINTR) {
  }
}

// One trial from start to its record in trials.jsonl: run, check, score; the kept log, written
// compressed, renamed into place before the record is appended (a record means its log is whole).
WorkerMessage RunOne(const SweepPlan& plan, const PlannedTrial& p,
                     const std::filesystem::path& logs_dir, bool keep_logs, MeshCache& meshes,
                     const sim::WorldMaker& worlds, scoring::TrialScorer& scorer,
                     ResultsAppender& appender) {
  const Task& task = plan.tasks[static_cast<std::size_t>(p.task)];
  const Scene& scene = plan.scenes[static_cast<std::size_t>(p.scene)];
  const auto trial_start = Clock::now();
  trial::TrialOptions trial_options = p.options;
  // The rules check the steps kept in memory: a log no one keeps is not written at all. A kept
  // one is written compressed, and renamed into place once the trial is done.
  const std::filesystem::path log = logs_dir / (p.id + ".jsonl.gz");
  const std::filesystem::path log_tmp = log.string() + ".tmp";
  if (keep_logs) {
    trial_options.log_file = log_tmp;
    trial_options.log_compression = LogCompression::kGzip;
  }
  TrialRecord record;
  try {
    record = trial::RunJudgedTrial(task, scene, p.strategy.name, p.strategy.params, trial_options,
                                   meshes, worlds, scorer);
  } catch (const std::exception& e) {
    // A trial that cannot run is a result, with its reason; the sweep goes on.
    record = FailedTrial(p, task, scene, e.what());
  }
  const auto trial_end = Clock::now();
  record.extra["sweep"] = SweepMember(p);
  std::error_code ec;
  if (keep_logs && std::filesystem::exists(log_tmp, ec)) std::filesystem::rename(log_tmp, log);
  appender.Append(TrialToJsonLine(record));
  WorkerMessage done;
  done.outcome = record.outcome.value_or(Outcome::kError);
  done.trial_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(trial_end - trial_start).count();
  done.machinery_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - trial_end).count();
  return done;
}

// A worker process: takes the next pending trial from the shared counter until none is left.
// It dies with the sweep (PR_SET_PDEATHSIG), so a killed sweep leaves no worker writing behind it.
[[noreturn]] void WorkerMain(const SweepPlan& plan, const std::vector<const PlannedTrial*>& pending,
                             std::atomic<long long>* next, const std::filesystem::path& out_dir,
                             const std::filesystem::path& logs_dir, bool keep_logs, int report_fd,
                             pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
  WorkerMessage m;
  m.pid = static_cast<int>(::getpid());
  try {
    MeshCache meshes;
    const sim::WorldMaker worlds;
    scoring::TrialScorer scorer;
    ResultsAppender appender(out_dir / "trials.jsonl");
    for (long long i; (i = (*next)++) < static_cast<long long>(pending.size());) {
      m.kind = WorkerMessage::kStarted;
      m.index = static_cast<int>(i);
      Send(report_fd, m);
      WorkerMessage done = RunOne(plan, *pending[static_cast<std::size_t>(i)], logs_dir, keep_logs,
                                  meshes, worlds, scorer, appender);
      done.kind = WorkerMessage::kDone;
      done.pid = m.pid;
      done.index = m.index;
      Send(report_fd, done);
    }
  } catch (const std::exception& e) {
    // The results cannot be written (a full disk, a removed folder): every worker stops.
    m.kind = WorkerMessage::kFatal;
    std::snprintf(m.text, sizeof m.text, "%s", e.what());
    Send(report_fd, m);
    next->store(static_cast<long long>(pending.size()));
    ::_exit(3);
  }
  ::_exit(0);
}

std::string DeathOf(int status) {
  if (WIFSIGNALED(status)) {
    return "signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status));
  }
  return "exit status " + std::to_string(WEXITSTATUS(status));
}

// One writer to a sweep folder at a time: an exclusive flock on its .lock, taken before the
// folder's records are read and held by this process and, through fork, by its workers until the
// last of them has exited. A resume right after a kill -9 waits the moment a dying worker needs
// to write its last line and go; another sweep still writing the folder is refused.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& out_dir) {
    const std::filesystem::path file = out_dir / ".lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd_ < 0)
      throw InputError(file.string(), "",
                       std::string("cannot open the sweep folder's lock: ") + std::strerror(errno));
    constexpr int kTries = 300;  // 3 s, at 10 ms
    for (int i = 0; ::flock(fd_, LOCK_EX | LOCK_NB) != 0; ++i) {
      if (errno != EWOULDBLOCK && errno != EINTR)
        throw InputError(file.string(), "", std::string("cannot lock: ") + std::strerror(errno));
      if (i == kTries) {
        char holder[32] = {};
        const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
        ::close(fd_);
        const std::string pid =
            n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string();
        throw InputError(
            out_dir.string(), "",
            "another sweep" +
                (pid.empty() ? std::string() : " (process " + pid.substr(0, pid.find('\n')) + ")") +
                " is writing this folder (it holds .lock); let it finish or stop it first");
      }
      ::usleep(10000);
    }
    // The holder's process id, for the message a second writer gets.
    const std::string pid = std::to_string(::getpid()) + "\n";
    const bool named = ::ftruncate(fd_, 0) == 0 &&
                       ::pwrite(fd_, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
    (void)named;  // unnamed, only the message lacks the holder's id: the lock itself holds
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// The record of a trial whose worker did not finish it: killed by the sweep for running past the
// limit (not retried: it would run as long again), or died otherwise (counted, retried once on
// resume).
std::string AbortedTrialLine(const SweepPlan& plan, const PlannedTrial& p, const std::string& why,
                             int worker_deaths) {
  TrialRecord record = FailedTrial(p, plan.tasks[static_cast<std::size_t>(p.task)],
                                   plan.scenes[static_cast<std::size_t>(p.scene)], why);
  record.extra["sweep"] = SweepMember(p);
  if (worker_deaths > 0) record.extra["sweep"]["worker_deaths"] = worker_deaths;
  return TrialToJsonLine(record);
}

// A worker process the sweep started: the pending trial it runs (-1: between trials), since when.
struct Worker {
  int index = -1;
  Clock::time_point started;
  bool killed_for_time = false;
};

}  // namespace

SweepSummary RunSweep(const SweepPlan& plan, const std::filesystem::path& out_dir,
                      const RunnerOptions& options) {
  const FolderLock lock(out_dir);
  const auto started = Clock::now();
  SweepSummary summary;
  summary.shard_trials = static_cast<int>(plan.trials.size());
  const std::filesystem::path trials_file = out_dir / "trials.jsonl";
  const auto done = ReadCompletedTrials(trials_file, &summary.torn_line);
  std::vector<const PlannedTrial*> pending;
  std::vector<int> deaths_before;  // per pending trial
  for (const auto& p : plan.trials) {
    const auto it = done.find(p.id);
    if (it != done.end() && it->second.worker_deaths != 1) {
      ++summary.already_done;
    } else {
      pending.push_back(&p);
      deaths_before.push_back(it != done.end() ? it->second.worker_deaths : 0);
    }
  }
  const std::filesystem::path logs_dir = out_dir / "logs";  // written only with --logs
  if (options.keep_logs) std::filesystem::create_directories(logs_dir);
  ResultsAppender appender(trials_file);  // the sweep's own records: trials whose worker died
  Progress progress(options, summary.shard_trials, summary.already_done);

  // Worker processes, not threads: two Bullet trials in two processes run 1.9× as fast as one on
  // two cores, in two threads of one process 1.7× (docs/sweeps.md); and a trial that crashes or
  // runs past the limit takes only its worker down, and another takes its place.
  void* shared = ::mmap(nullptr, sizeof(std::atomic<long long>), PROT_READ | PROT_WRITE,
                        MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw std::runtime_error("mmap of the sweep's work counter failed");
  auto* next = new (shared) std::atomic<long long>(0);
  long long trial_ns = 0, machinery_ns = 0;
  std::string fatal;
  const double setup_s = std::chrono::duration<double>(Clock::now() - started).count();
  const long long total = static_cast<long long>(pending.size());
  int report[2];
  if (::pipe2(report, O_CLOEXEC | O_NONBLOCK) != 0)
    throw std::runtime_error("pipe for the sweep's workers failed");
  std::map<pid_t, Worker> workers;
  auto start_worker = [&] {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork of a sweep worker failed");
    if (pid == 0) {
      ::close(report[0]);
      WorkerMain(plan, pending, next, out_dir, logs_dir, options.keep_logs, report[1], ::getppid());
    }
    workers[pid] = Worker{};
  };
  // Every message in the pipe now; a worker's last ones are there before its exit is seen.
  auto read_messages = [&] {
    WorkerMessage m;
    for (ssize_t n; (n = ::read(report[0], &m, sizeof m)) == static_cast<ssize_t>(sizeof m) ||
                    (n < 0 && errno == EINTR);) {
      if (n < 0) continue;
      Worker& w = workers[m.pid];
      if (m.kind == WorkerMessage::kStarted) w = {m.index, Clock::now(), false};
      if (m.kind == WorkerMessage::kFatal) fatal = m.text;
      if (m.kind == WorkerMessage::kDone) {
        w.index = -1;
        trial_ns += m.trial_ns;
        machinery_ns += m.machinery_ns;
        ++summary.ran;
        summary.outcomes.Add(m.outcome);
        progress.TrialDone(m.outcome);
      }
    }
  };
  const int jobs = static_cast<int>(std::clamp<long long>(options.jobs, 1, std::max(1LL, total)));
  for (int j = 0; j < jobs && total > 0; ++j) start_worker();
  while (!workers.empty()) {
    pollfd readable = {report[0], POLLIN, 0};
    ::poll(&readable, 1, 100);
    read_messages();
    for (auto& [pid, w] : workers) {
      if (w.index < 0 || w.killed_for_time) continue;
      if (std::chrono::duration<double>(Clock::now() - w.started).count() > options.trial_limit_s) {
        ::kill(pid, SIGKILL);
        w.killed_for_time = true;
      }
    }
    std::vector<std::pair<pid_t, int>> exited;
    for (int status = 0;;) {
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid <= 0) break;
      exited.emplace_back(pid, status);
    }
    if (exited.empty()) continue;
    read_messages();
    for (const auto& [pid, status] : exited) {
      const Worker w = workers[pid];
      workers.erase(pid);
      if (w.index >= 0 && fatal.empty()) {
        // The worker died inside a trial: that trial is an error, and another worker takes the
        // rest.
        const PlannedTrial& p = *pending[static_cast<std::size_t>(w.index)];
        char limit[32];
        std::snprintf(limit, sizeof limit, "%g", options.trial_limit_s);
        const int deaths = deaths_before[static_cast<std::size_t>(w.index)] + 1;
        appender.Append(
            w.killed_for_time
                ? AbortedTrialLine(plan, p,
                                   std::string("stopped: it ran past the sweep's limit of ") +
                                       limit + " s per trial",
                                   0)
                : AbortedTrialLine(
                      plan, p,
                      "the worker process died (" + DeathOf(status) + ") running this trial",
                      deaths));
        ++summary.ran;
        summary.outcomes.Add(Outcome::kError);
        progress.TrialDone(Outcome::kError);
      }
      if (fatal.empty() && next->load() < total) start_worker();
    }
  }
  ::close(report[0]);
  ::close(report[1]);
  ::munmap(shared, sizeof(std::atomic<long long>));
  progress.Finish();
  if (!fatal.empty()) throw InputError((out_dir / "trials.jsonl").string(), "", fatal);

  summary.trials_s = static_cast<double>(trial_ns) * 1e-9;
  const auto results_start = Clock::now();
  WriteCanonicalResults(plan, {trials_file}, out_dir / "results.jsonl");
  const auto finished = Clock::now();
  summary.wall_s = std::chrono::duration<double>(finished - started).count();
  summary.machinery_s = static_cast<double>(machinery_ns) * 1e-9 + setup_s +
                        std::chrono::duration<double>(finished - results_start).count();
  return summary;
}

void WriteCanonicalResults(const SweepPlan& plan,
                           const std::vector<std::filesystem::path>& trial_files,
                           const std::filesystem::path& results_file) {
  std::map<std::string, std::string> lines;
  for (const auto& file : trial_files) {
    for (auto& [id, trial] : ReadCompletedTrials(file)) lines.emplace(id, std::move(trial.line));
  }
  std::string out;
  int missing = 0;
  for (const auto& p : plan.trials) {
    const auto it = lines.find(p.id);
    if (it == lines.end()) {
      ++missing;
      continue;
    }
    out += it->second + "\n";
  }
  if (missing > 0) {
    throw InputError(results_file.string(), "",
                     std::to_string(missing) + " of the sweep's " +
                         std::to_string(plan.trials.size()) + " trials have no record yet");
  }
  const std::filesystem::path temporary = results_file.string() + ".tmp";
  {
    std::ofstream f(temporary, std::ios::binary);
    f << out;
    if (!f) throw InputError(temporary.string(), "", "cannot write");
  }
  std::filesystem::rename(temporary, results_file);
}

}  // namespace ihm::sweep
