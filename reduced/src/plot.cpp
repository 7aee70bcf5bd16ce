// PNG plots through gnuplot (pngcairo): data and script in a private temporary directory, the
// picture written under a temporary name and renamed once gnuplot has succeeded.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "reduced/output.hpp"

namespace reduced {
namespace {

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "tumbler-plot-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary directory");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

void run_gnuplot(const TempDir& dir, const std::string& script, const std::string& output) {
  const std::string partial = output + ".partial.png";
  {
    std::ofstream s(dir.file("plot.gp"));
    s << "set terminal pngcairo size 960,640 font 'Sans,11'\nset output '" << partial << "'\n"
      << script;
  }
  const std::string cmd = "gnuplot '" + dir.file("plot.gp") + "' 2>'" + dir.file("err.txt") + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream e(dir.file("err.txt"));
    std::stringstream msg;
    msg << e.rdbuf();
    std::remove(partial.c_str());
    throw std::runtime_error("gnuplot failed for " + output + ": " + msg.str());
  }
  if (std::rename(partial.c_str(), output.c_str()) != 0)
    throw std::runtime_error("cannot rename " + partial + " to " + output);
}

}  // namespace

void plot_prediction(const std::string& prefix, const Prediction& p, const std::string& title) {
  const TempDir dir;
  const auto& tr = p.transient;
  {
    std::ofstream d(dir.file("profiles.dat"));
    d.precision(10);
    // A few samples spread over the transient, on a log scale of the sample index.
    std::vector<size_t> pick;
    const size_t n = tr.profiles.size();
    for (double q : {0.0, 0.35, 0.5, 0.6, 0.7, 0.8, 1.0})
      if (n > 0) pick.push_back(static_cast<size_t>(std::lround(q * static_cast<double>(n - 1))));
    for (size_t k : pick) {
      d << "# t = " << tr.times[k] << "\n";
      for (size_t i = 0; i < p.x_centres.size(); ++i)
        d << p.x_centres[i] << ' ' << tr.profiles[k][i] << "\n";
      d << "\n\n";
    }
    std::ofstream s(dir.file("steady.dat"));
    s.precision(10);
    for (size_t i = 0; i < p.x_centres.size(); ++i)
      s << p.x_centres[i] << ' ' << p.steady_analytic_on_cells[i] << "\n";
    std::ofstream i(dir.file("index.dat"));
    i.precision(10);
    for (size_t k = 1; k < tr.times.size(); ++k) i << tr.times[k] << ' ' << tr.index[k] << "\n";
    std::ofstream times(dir.file("times.txt"));
    for (size_t k : pick) times << tr.times[k] << "\n";
  }
  std::ostringstream labels;
  {
    std::ifstream times(dir.file("times.txt"));
    double t;
    int b = 0;
    std::string sep = "plot ";
    while (times >> t) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "'%s' index %d with lines lw 2 title 't = %.3g s'",
                    dir.file("profiles.dat").c_str(), b++, t);
      labels << sep << buf;
      sep = ", ";
    }
    if (std::isfinite(p.index_steady_analytic))
      labels << sep << "'" << dir.file("steady.dat") << "' with lines dt 2 lw 2 lc 'black' "
             << "title 'analytic steady state'";
    labels << "\n";
  }
  run_gnuplot(dir,
              "set title '" + title + "' noenhanced\nset xlabel 'x [m] (0 = equator)'\n"
              "set ylabel 'c, large-particle fraction'\nset yrange [-0.02:1.02]\nset key outside\n" +
                  labels.str(),
              prefix + "_profiles.png");
  char summary[200];
  std::snprintf(summary, sizeof summary, "I_inf = %.4f, t_half = %.4g s, pattern %s",
                p.index_final, p.t_half, to_string(p.pattern).c_str());
  run_gnuplot(dir,
              "set title \"" + title + "\\n" + summary +
                  "\" noenhanced\nset logscale x\nset xlabel 't [s]'\nset ylabel 'I (paper eq. 1)'\n"
                  "set key center left\nset grid\nplot '" + dir.file("index.dat") +
                  "' with lines lw 2 title 'I(t)', " +
                  (std::isfinite(p.index_steady_analytic)
                       ? std::to_string(p.index_steady_analytic) +
                             " dt 2 lc 'black' title 'analytic steady I', "
                       : std::string()) +
                  std::to_string(p.index_max) +
                  " dt 3 lc 'red' title 'I_max(f,φ)' noenhanced, " + std::to_string(p.index_min) +
                  " dt 3 lc 'blue' title '−I_max(f,1−φ)' noenhanced\n",
              prefix + "_index.png");
}

void plot_phase_diagram(const std::string& path, const std::vector<PhasePoint>& points,
                        const std::string& x_label, const std::string& y_label,
                        const std::string& title) {
  const TempDir dir;
  {
    std::ofstream d(dir.file("phase.dat"));
    d.precision(10);
    double last_y = NAN;
    for (const auto& q : points) {
      if (!std::isnan(last_y) && q.y != last_y) d << "\n";  // gnuplot grid rows
      d << q.x << ' ' << q.y << ' ' << q.index << "\n";
      last_y = q.y;
    }
    // Patterns the colour cannot show: "none" and "multi-band" get their own markers.
    std::ofstream none(dir.file("none.dat")), multi(dir.file("multi.dat"));
    none << "nan nan 0\n";
    multi << "nan nan 0\n";
    for (const auto& q : points) {
      if (q.pattern == "none") none << q.x << ' ' << q.y << " 0\n";
      if (q.pattern == "multi-band") multi << q.x << ' ' << q.y << " 0\n";
    }
  }
  run_gnuplot(dir,
              "set title '" + title + "' noenhanced\nset xlabel '" + x_label + "'\nset ylabel '" + y_label +
                  "'\nset palette defined (-0.45 'blue', 0 'white', 0.45 'red')\n"
                  "set cbrange [-0.45:0.45]\nset cblabel 'I_{inf} (> 0 LSL, < 0 SLS)'\n"
                  "set view map\nset pm3d map corners2color c1\n"
                  "set contour base\nset cntrparam levels discrete 0\nunset clabel\n"
                  "splot '" + dir.file("phase.dat") + "' using 1:2:3 with pm3d notitle, '" +
                  dir.file("phase.dat") + "' using 1:2:3 with lines nosurface lc 'black' lw 2 "
                  "title 'I = 0', '" + dir.file("none.dat") + "' using 1:2:3 with points pt 2 "
                  "lc 'black' nocontour title 'none (|I| < 0.05)', '" + dir.file("multi.dat") +
                  "' using 1:2:3 with points pt 8 lc 'dark-green' nocontour title 'multi-band'\n",
              path);
}

}  // namespace reduced
