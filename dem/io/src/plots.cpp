// Curves drawn by gnuplot (Debian gnuplot-nox): data and script go to temporary files beside the
// picture, gnuplot is spawned without a shell, and its PNG is renamed into place on success.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dem/io/outputs.hpp"
#include "dem/io/pictures.hpp"

extern char** environ;

namespace dem {

namespace {

namespace fs = std::filesystem;

// Removes the temporary files whatever happens.
struct TempFiles {
  std::vector<std::string> paths;
  ~TempFiles() {
    std::error_code ec;
    for (const auto& p : paths) fs::remove(p, ec);
  }
};

// A gnuplot single-quoted string: no escapes, '' for a quote.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// The start of every gnuplot script here: a PNG terminal of the given size, output, title, axes.
void write_script_head(std::ostream& g, const std::string& png, const std::string& title,
                       const std::string& xlabel, const std::string& ylabel, const char* size) {
  g << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
    << "  set terminal pngcairo size " << size << " noenhanced font 'Sans,11'\n"
    << "} else {\n  set terminal png size " << size << " noenhanced\n}\n"
    << "set output " << quoted(png) << "\n"
    << "set title " << quoted(title) << "\n"
    << "set xlabel " << quoted(xlabel) << "\nset ylabel " << quoted(ylabel) << "\n";
}

std::string hex(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

void run_gnuplot(const std::string& script, const std::string& log, const std::string& target) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string prog = "gnuplot";
  char* argv[] = {prog.data(), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error("cannot draw " + target + ": gnuplot could not be started (" +
                             std::strerror(rc) +
                             "); install it (Debian: apt-get install gnuplot-nox)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    // posix_spawnp reports a missing program as exit status 127 from the child on glibc.
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && text.str().empty())
      throw std::runtime_error("cannot draw " + target +
                               ": gnuplot not found on PATH; install it (Debian: apt-get install "
                               "gnuplot-nox)");
    throw std::runtime_error("cannot draw " + target + ": gnuplot failed: " + text.str());
  }
}

// One x column and named y columns, drawn as lines, written to `path`.
void plot(const std::string& path, const std::string& title, const std::string& xlabel,
          const std::string& ylabel, const std::vector<double>& x, const Curves& curves,
          const std::vector<Rgb>& colours, const std::string& extra) {
  if (curves.empty()) throw std::invalid_argument("cannot draw " + path + ": no curves");
  for (const auto& [name, y] : curves)
    if (y.size() != x.size())
      throw std::invalid_argument("cannot draw " + path + ": curve '" + name + "' has " +
                                  std::to_string(y.size()) + " points, x has " +
                                  std::to_string(x.size()));
  if (x.empty()) throw std::invalid_argument("cannot draw " + path + ": no points");
  TempFiles tmp{{path + ".dat.tmp", path + ".gp.tmp", path + ".log.tmp", path + ".tmp"}};
  const std::string &data = tmp.paths[0], &script = tmp.paths[1], &log = tmp.paths[2],
                    &png = tmp.paths[3];
  {
    std::ofstream d(data);
    d.precision(17);
    for (std::size_t k = 0; k < x.size(); ++k) {
      d << x[k];
      for (const auto& c : curves) d << ' ' << c.second[k];
      d << '\n';
    }
    if (!d) throw std::runtime_error("cannot write " + data);
  }
  {
    std::ofstream g(script);
    write_script_head(g, png, title, xlabel, ylabel, "900,600");
    g << "set grid\nset key top right\n" << extra << "plot ";
    for (std::size_t k = 0; k < curves.size(); ++k) {
      g << (k ? ", " : "") << quoted(data) << " using 1:" << k + 2 << " with lines lw 2";
      if (k < colours.size()) g << " lc rgb " << quoted(hex(colours[k]));
      g << " title " << quoted(curves[k].first);
    }
    g << "\nset output\n";
    if (!g) throw std::runtime_error("cannot write " + script);
  }
  run_gnuplot(script, log, path);
  std::error_code ec;
  mark_png(png);  // this program's picture (outputs.hpp)
  fs::rename(png, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + png + " to " + path + ": " + ec.message());
}

}  // namespace

void plot_paths_png(const std::string& path, const std::string& title, const std::string& xlabel,
                    const std::string& ylabel, const std::vector<PlotPath>& paths,
                    const std::vector<PlotMarker>& markers, bool equal_axes, bool log_x) {
  std::size_t drawn = 0;
  for (const auto& q : paths) {
    if (q.a.size() != q.b.size())
      throw std::invalid_argument("cannot draw " + path + ": path '" + q.label + "' has " +
                                  std::to_string(q.a.size()) + " a and " +
                                  std::to_string(q.b.size()) + " b values");
    drawn += q.a.empty() ? 0 : 1;
  }
  if (drawn == 0 && markers.empty()) throw std::invalid_argument("cannot draw " + path + ": nothing to draw");
  TempFiles tmp{{path + ".dat.tmp", path + ".gp.tmp", path + ".log.tmp", path + ".tmp"}};
  const std::string &data = tmp.paths[0], &script = tmp.paths[1], &log = tmp.paths[2],
                    &png = tmp.paths[3];
  std::vector<std::string> items;
  {
    std::ofstream d(data);
    d.precision(17);
    int block = 0;
    for (const auto& q : paths) {
      if (q.a.empty()) continue;
      for (std::size_t k = 0; k < q.a.size(); ++k)
        if (std::isfinite(q.a[k]) && std::isfinite(q.b[k])) d << q.a[k] << ' ' << q.b[k] << '\n';
        else d << '\n';  // a gap
      d << "\n\n";
      std::string it = quoted(data) + " index " + std::to_string(block++) + " using 1:2 with " +
                       (q.points ? "points pt 7 ps 0.6" : "lines lw 2") +
                       (q.dashed ? " dt 2" : "") + " lc rgb " + quoted(hex(q.colour)) +
                       (q.label.empty() ? " notitle" : " title " + quoted(q.label));
      items.push_back(it);
    }
    for (const auto& m : markers) {
      d << m.a << ' ' << m.b << "\n\n\n";
      items.push_back(quoted(data) + " index " + std::to_string(block++) + " using 1:2 with points pt " +
                      (m.cross ? "2 ps 2" : "6 ps 2") + " lw 2 lc rgb " + quoted(hex(m.colour)) + " notitle");
    }
    if (!d) throw std::runtime_error("cannot write " + data);
  }
  {
    std::ofstream g(script);
    write_script_head(g, png, title, xlabel, ylabel, "900,700");
    g << "set grid\nset key outside right top\n" << (equal_axes ? "set size ratio -1\n" : "")
      << (log_x ? "set logscale x\n" : "") << "plot ";
    for (std::size_t k = 0; k < items.size(); ++k) g << (k ? ", " : "") << items[k];
    g << "\nset output\n";
    if (!g) throw std::runtime_error("cannot write " + script);
  }
  run_gnuplot(script, log, path);
  std::error_code ec;
  mark_png(png);  // this program's picture (outputs.hpp)
  fs::rename(png, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + png + " to " + path + ": " + ec.message());
}

void plot_series_png(const std::string& path, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<double>& t,
                     const Curves& curves) {
  plot(path, title, xlabel, ylabel, t, curves, {}, "");
}

void plot_profiles_png(const std::string& path, const std::vector<double>& x,
                       const std::vector<double>& c_small, const std::vector<double>& c_large,
                       const std::string& title) {
  std::vector<double> x_mm(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) x_mm[k] = x[k] * 1e3;
  plot(path, title, "x [mm]", "volume fraction", x_mm, {{"small", c_small}, {"large", c_large}},
       {kSmallColour, kLargeColour}, "set yrange [0:1]\n");
}

}  // namespace dem
