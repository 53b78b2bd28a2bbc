#include "runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <thread>

#include "app_util.hpp"
#include "json_file.hpp"
#include "results.hpp"

namespace perceptive::app {

namespace {

std::atomic<bool> g_stop{false};
void onStop(int) { g_stop.store(true); }

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

std::string clock(double s) {
  if (!std::isfinite(s) || s < 0.0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

struct Running {
  pid_t pid = -1;
  std::size_t trial = 0;
  double started_unix = 0.0;
  std::chrono::steady_clock::time_point started;
  bool timed_out = false;
  std::chrono::steady_clock::time_point kill_at;  // SIGKILL after the grace period once SIGINTed
  bool interrupted = false;
};

std::string tmpReportPath(const Trial& t) { return "trials/." + t.id + ".report.tmp"; }

pid_t startTrial(const Campaign& campaign, const Trial& trial, const RunnerOptions& o) {
  const std::vector<std::string> argv = trialCommand(campaign, trial, o.run_trial, tmpReportPath(trial), "");
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const std::string log = o.out_dir + "/logs/" + trial.id + ".log";
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    const int null_fd = open("/dev/null", O_WRONLY);
    const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (null_fd >= 0) dup2(null_fd, STDOUT_FILENO);
    if (log_fd >= 0) dup2(log_fd, STDERR_FILENO);
    if (chdir(o.out_dir.c_str()) != 0) _exit(126);
    execv(cargv[0], cargv.data());
    std::fprintf(stderr, "run_experiments: exec %s: %s\n", cargv[0], std::strerror(errno));
    _exit(127);
  }
  if (pid > 0) setpgid(pid, pid);  // also from the parent: no race with an early kill
  return pid;
}

// Writes the record of a trial that ended with `status`.
bool recordTrial(const Campaign& campaign, const Trial& trial, const RunnerOptions& o, const Running& r, int status) {
  const std::string tmp = o.out_dir + "/" + tmpReportPath(trial);
  std::optional<Json> report = readRecord(tmp);
  std::remove(tmp.c_str());
  std::string st;
  if (r.timed_out) {
    st = "timed_out";
  } else if (WIFSIGNALED(status)) {
    st = "crashed";
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !report) {
    st = "failed";
  } else {
    st = "ran";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.started).count();
  Json rec = Json::object();
  rec["campaign"] = {{"id", trial.id},
                     {"cell", campaign.cells[trial.cell].name},
                     {"trial", trial.index + 1},
                     {"status", st},
                     {"exit", describeStatus(status)},
                     {"wall_s", wall},
                     {"started_unix_s", r.started_unix},
                     {"finished_unix_s", unixNow()},
                     {"args", trial.args}};
  if (report) {
    for (auto it = report->begin(); it != report->end(); ++it) {
      if (it.key() != "campaign") rec[it.key()] = it.value();
    }
  }
  try {
    writeFileAtomic(o.out_dir + "/" + trialRecordPath(trial), rec.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "run_experiments: " << e.what() << "\n";
  }
  return recordSuccess(rec);
}

}  // namespace

std::vector<std::string> trialCommand(const Campaign& campaign, const Trial& trial, const std::string& run_trial,
                                      const std::string& report_path, const std::string& out_prefix) {
  std::vector<std::string> argv = {run_trial};
  argv.insert(argv.end(), trial.args.begin(), trial.args.end());
  argv.insert(argv.end(), {"--report", out_prefix + report_path});
  if (trial.plot) argv.insert(argv.end(), {"--plot", out_prefix + tracePlotPath(campaign, trial)});
  return argv;
}

RunnerResult runTrials(const Campaign& campaign, const std::vector<Trial>& trials, const RunnerOptions& o) {
  RunnerResult res;
  makeDirs(o.out_dir + "/trials");
  makeDirs(o.out_dir + "/logs");
  makeDirs(o.out_dir + "/plots");
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const std::optional<Json> rec = readRecord(o.out_dir + "/" + trialRecordPath(trials[i]));
    if (rec && !(o.retry_failed && recordStatus(*rec) != "ran")) {
      ++res.skipped;
    } else {
      pending.push_back(i);
    }
  }
  res.to_run = static_cast<int>(pending.size());
  const int total = static_cast<int>(trials.size());
  std::fprintf(stderr, "run_experiments: %s: %d trials, %d already recorded, %d to run, %d at a time\n",
               campaign.name.c_str(), total, res.skipped, res.to_run, o.jobs);

  g_stop.store(false);
  struct sigaction sa {};
  sa.sa_handler = onStop;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::vector<Running> running;
  std::size_t next = 0;
  int failed = 0;
  bool bar_drawn = false, redraw = false;
  auto last_bar = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  const auto eta = [&]() -> double {
    if (res.finished == 0) return std::nan("");
    return elapsed() / res.finished * (res.to_run - res.finished);
  };
  const auto drawBar = [&] {
    const int done = res.skipped + res.finished;
    constexpr int kWidth = 30;
    const int fill = total > 0 ? kWidth * done / total : kWidth;
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r\033[K[%s] %d/%d  goal %d  not %d  running %zu  elapsed %s  ETA %s", bar.c_str(), done,
                 total, res.succeeded, res.finished - res.succeeded, running.size(), clock(elapsed()).c_str(),
                 clock(eta()).c_str());
    std::fflush(stderr);
    bar_drawn = true;
    last_bar = std::chrono::steady_clock::now();
  };

  while ((next < pending.size() && !g_stop.load()) || !running.empty()) {
    while (!g_stop.load() && next < pending.size() && static_cast<int>(running.size()) < o.jobs) {
      const Trial& t = trials[pending[next]];
      std::remove((o.out_dir + "/" + tmpReportPath(t)).c_str());
      Running r;
      r.trial = pending[next];
      r.started_unix = unixNow();
      r.started = std::chrono::steady_clock::now();
      r.pid = startTrial(campaign, t, o);
      ++next;
      if (r.pid < 0) {
        std::fprintf(stderr, "run_experiments: fork: %s\n", std::strerror(errno));
        g_stop.store(true);
        break;
      }
      running.push_back(r);
    }
    // Reap.
    for (std::size_t k = 0; k < running.size();) {
      Running& r = running[k];
      int status = 0;
      const pid_t w = waitpid(r.pid, &status, WNOHANG);
      if (w != r.pid) {
        const auto now = std::chrono::steady_clock::now();
        if (!r.timed_out && !r.interrupted && std::chrono::duration<double>(now - r.started).count() > o.trial_timeout_s) {
          r.timed_out = true;
          kill(-r.pid, SIGINT);
          r.kill_at = now + std::chrono::seconds(10);
        } else if (g_stop.load() && !r.interrupted && !r.timed_out) {
          r.interrupted = true;
          kill(-r.pid, SIGINT);
          r.kill_at = now + std::chrono::seconds(10);
        } else if ((r.timed_out || r.interrupted) && now > r.kill_at) {
          kill(-r.pid, SIGKILL);
          r.kill_at = now + std::chrono::hours(1);
        }
        ++k;
        continue;
      }
      const Trial& t = trials[r.trial];
      if (r.interrupted) {
        std::remove((o.out_dir + "/" + tmpReportPath(t)).c_str());
      } else {
        const bool ok = recordTrial(campaign, t, o, r, status);
        ++res.finished;
        if (ok) ++res.succeeded;
        const std::optional<Json> rec = readRecord(o.out_dir + "/" + trialRecordPath(t));
        const std::string cause = rec ? recordCause(*rec) : "not recorded";
        if (!rec || recordStatus(*rec) != "ran") ++failed;
        if (bar_drawn) std::fprintf(stderr, "\r\033[K");
        std::fprintf(stderr, "run_experiments: [%d/%d] %s: %s (%.1f s wall), ETA %s\n", res.skipped + res.finished,
                     total, t.id.c_str(), cause.c_str(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - r.started).count(),
                     clock(eta()).c_str());
        redraw = true;
      }
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
    if (o.progress_bar && redraw) {
      drawBar();
      redraw = false;
    }
    if (o.progress_bar && std::chrono::steady_clock::now() - last_bar > std::chrono::milliseconds(500)) drawBar();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (bar_drawn) std::fprintf(stderr, "\n");
  res.interrupted = g_stop.load() && res.finished < res.to_run;
  res.wall_s = elapsed();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  std::fprintf(stderr, "run_experiments: %d trials run in %.1f s (%d reached the goal, %d did not run to their end)%s\n",
               res.finished, res.wall_s, res.succeeded, failed, res.interrupted ? ", interrupted" : "");
  return res;
}

}  // namespace perceptive::app
