#include "python_figures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace app {

namespace fs = std::filesystem;

std::string plot_script() {
  if (const char* dir = std::getenv("TUMBLER_PYTHON_DIR")) return (fs::path(dir) / "tumbler_plot.py").string();
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  const fs::path installed = exe.parent_path().parent_path() / "share" / "tumbler" / "python" / "tumbler_plot.py";
  if (fs::exists(installed)) return installed.string();
  return (fs::path(TUMBLER_SOURCE_DIR) / "python" / "tumbler_plot.py").string();
}

void draw_with_python(const std::vector<std::string>& args) {
  const std::string script = plot_script();
  if (!fs::exists(script))
    throw std::runtime_error("the figure script " + script + " is missing (set TUMBLER_PYTHON_DIR to the folder of tumbler_plot.py)");
  const char* env = std::getenv("TUMBLER_PYTHON");
  const std::string python = env ? env : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::vector<std::string> argv{python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start " + python);
  if (pid == 0) {
    execvp(c[0], c.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    throw std::runtime_error(cmd + " failed" +
                             (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? std::string(" (no ") + python + ")" : std::string()) +
                             " (its message above)");
  }
}

}  // namespace app
