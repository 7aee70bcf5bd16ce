#include "sweep/runner.hpp"

#include <fnmatch.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <ostream>
#include <thread>
#include <vector>

#include "dem/tumbler/run.hpp"

namespace sweep {

namespace fs = std::filesystem;

namespace {
std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%FT%TZ", std::gmtime(&t));
  return b;
}

// The child's status as `tumbler run`'s exit status (a signal counts as a failure).
int run_child(const std::vector<std::string>& argv) {
  const pid_t pid = fork();
  if (pid < 0) return 2;
  if (pid == 0) {
    // Background priority that holds under autogroup scheduling, where nice acts only within a
    // group: setsid gives the chunk an autogroup of its own, lowered to 19; the caller's stays as it is.
    setsid();
    if (FILE* g = std::fopen("/proc/self/autogroup", "w")) {
      std::fputs("19", g);
      std::fclose(g);
    }
    setpriority(PRIO_PROCESS, 0, 19);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 2;
}
}  // namespace

int run_task(const SweepDir& d, std::size_t point, const TaskOptions& o) {
  if (point >= d.points.size())
    throw std::invalid_argument("point = " + std::to_string(point) + ": the sweep has points 0 to " +
                                std::to_string(d.points.size() - 1));
  const Point& p = d.points[point];
  const PointState s = d.state(p);
  if (s == PointState::finished) return 0;
  if (s == PointState::failed) return 2;
  dem::RunOptions r;
  r.case_path = d.case_path(p);
  r.output = d.run_path(p);
  r.resume = s == PointState::resumable;
  r.force = !r.resume;  // no checkpoint yet: start again (replaces only a stray .partial of ours)
  r.until_settled = d.spec.until_settled;
  r.stop_after_wall_seconds = o.stop_after_s;
  r.stop_while_pouring = false;  // a pour longer than a chunk would otherwise never end
  r.progress = false;
  r.pictures = true;
  if (o.threads > 0) r.overrides.push_back("run.threads=" + std::to_string(o.threads));
  const std::string log_path = (fs::path(d.dir) / (p.name + ".log")).string();
  std::ofstream log(log_path, std::ios::app);
  log << "== " << utc_now() << " " << p.name << (r.resume ? " --resume" : " (start)") << std::endl;
  try {
    const dem::RunSummary sum = dem::run_case(r, log);
    return sum.completed ? 0 : dem::kExitStopped;
  } catch (const std::exception& e) {
    log << "failed: " << e.what() << std::endl;
    std::ofstream((fs::path(d.dir) / (p.name + ".failed")).string()) << e.what() << "\n";
    return 2;
  }
}

int run_local(const SweepDir& d, const LocalOptions& o, std::ostream& log) {
  std::mutex m;
  int failed = 0;
  auto worker = [&](int w) {
    for (;;) {
      bool pending = false;
      for (std::size_t k = static_cast<std::size_t>(w); k < d.points.size(); k += static_cast<std::size_t>(o.jobs)) {
        const Point& p = d.points[k];
        const PointState s = d.state(p);
        if (s == PointState::finished || s == PointState::failed) continue;
        if (!o.only.empty() && fnmatch(o.only.c_str(), p.name.c_str(), 0) != 0) continue;
        pending = true;
        {
          std::lock_guard<std::mutex> g(m);
          log << "== " << utc_now() << " " << p.name << " (" << to_string(s) << ")" << std::endl;
        }
        char chunk[32];
        std::snprintf(chunk, sizeof chunk, "%.17g", o.chunk_s);
        const int status = run_child({o.executable, "sweep", "task", d.dir, std::to_string(k), "--stop-after", chunk});
        if (status != 0 && status != dem::kExitStopped) {
          std::lock_guard<std::mutex> g(m);
          ++failed;
          // A child killed by a signal wrote no .failed: mark it, or the point would run forever.
          const fs::path marker = fs::path(d.dir) / (p.name + ".failed");
          if (!fs::exists(marker)) std::ofstream(marker) << "exit status " << status << "\n";
          log << "   " << p.name << " failed (exit status " << status << "): see " << (fs::path(d.dir) / (p.name + ".log")).string()
              << std::endl;
        }
      }
      if (!pending) return;
    }
  };
  std::vector<std::thread> workers;
  for (int w = 0; w < o.jobs; ++w) workers.emplace_back(worker, w);
  for (auto& t : workers) t.join();
  write_manifest(d);
  return failed;
}

}  // namespace sweep
