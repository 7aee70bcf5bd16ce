#include "sweep/slurm.hpp"

#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace sweep {

double slurm_seconds(const std::string& t) {
  // sbatch --time: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
  std::smatch m;
  const std::regex days(R"((\d+)-(\d+)(?::(\d+))?(?::(\d+))?)"), plain(R"((\d+)(?::(\d+))?(?::(\d+))?)");
  double s = 0;
  if (std::regex_match(t, m, days)) {
    s = 86400.0 * std::stod(m[1]) + 3600.0 * std::stod(m[2]) + (m[3].matched ? 60.0 * std::stod(m[3]) : 0) +
        (m[4].matched ? std::stod(m[4]) : 0);
  } else if (std::regex_match(t, m, plain)) {
    if (m[3].matched) s = 3600.0 * std::stod(m[1]) + 60.0 * std::stod(m[2]) + std::stod(m[3]);
    else if (m[2].matched) s = 60.0 * std::stod(m[1]) + std::stod(m[2]);
    else s = 60.0 * std::stod(m[1]);
  } else {
    throw std::invalid_argument("--time = '" + t + "': expected sbatch's form, e.g. 01:00:00, 30:00 or 2-00:00:00");
  }
  if (s <= 0) throw std::invalid_argument("--time = '" + t + "': must be longer than 0");
  return s;
}

std::string slurm_script(const SweepDir& d, const SlurmOptions& o) {
  namespace fs = std::filesystem;
  const double limit = slurm_seconds(o.time_limit);
  if (!(o.margin_s >= 0 && o.margin_s < limit - 10))
    throw std::invalid_argument("--margin-s = " + std::to_string(o.margin_s) + ": must be in [0, " +
                                std::to_string(limit - 10) + "] s, so the run has at least 10 s of the " +
                                o.time_limit + " limit");
  if (o.cpus_per_task < 1 || o.cpus_per_task > 256)
    throw std::invalid_argument("--cpus-per-task = " + std::to_string(o.cpus_per_task) + ": must be in [1, 256]");
  const std::string dir = fs::absolute(d.dir).lexically_normal().string();
  std::ostringstream s;
  s << kSlurmHeader << " " << dir << ": one array task per point (" << d.points.size() << ")\n"
    << "#SBATCH --job-name=" << fs::path(dir).filename().string() << "\n"
    << "#SBATCH --array=0-" << d.points.size() - 1 << "\n"
    << "#SBATCH --time=" << o.time_limit << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --open-mode=append\n"  // a requeued task appends to its log
    << "#SBATCH --output=" << dir << "/slurm-%A_%a.out\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  s << "set -u\n"
    << "tumbler=" << o.executable << "\n"
    << "point=$SLURM_ARRAY_TASK_ID\n"
    << "# The run stops " << o.margin_s << " s before the limit, with its checkpoint, and this task\n"
    << "# requeues its own array element (never the whole array: the last element's job id is the\n"
    << "# array's) until the point is finished. Exit status: 0 finished, 3 stopped, else failed.\n"
    << "\"$tumbler\" sweep task " << dir << " \"$point\" --stop-after " << limit - o.margin_s << " --threads "
    << o.cpus_per_task << "\n"
    << "status=$?\n"
    << "case $status in\n"
    << "  0) echo \"point $point finished\" ;;\n"
    << "  3) if (( ${SLURM_RESTART_COUNT:-0} >= " << o.max_requeues << " )); then\n"
    << "       echo \"point $point: still unfinished after " << o.max_requeues << " requeues; giving up\"; exit 1\n"
    << "     fi\n"
    << "     echo \"point $point stopped at the limit: requeued\"\n"
    << "     scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\" ;;\n"
    << "  *) echo \"point $point failed (exit status $status): see its .log and .failed in " << dir << "\"; exit \"$status\" ;;\n"
    << "esac\n";
  return s.str();
}

}  // namespace sweep
