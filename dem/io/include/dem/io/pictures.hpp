// Pictures of a run (paper Figs. 2, 4, 5, 6): particle images rasterised here and written with
// libpng; curves drawn by gnuplot. Every picture is written to a temporary file and renamed on
// success, so a failed drawing never leaves a truncated PNG under the final name.
//
// Colours: small particles (species 0) blue, large (species 1) red, wall particles (fixed, or
// species < 0) grey, background white, tumbler outline black.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dem/engine/particles.hpp"

namespace dem {

using Rgb = std::array<std::uint8_t, 3>;
inline constexpr Rgb kSmallColour{40, 90, 220};
inline constexpr Rgb kLargeColour{220, 50, 40};
inline constexpr Rgb kWallColour{150, 150, 150};
inline constexpr Rgb kBackground{255, 255, 255};
inline constexpr Rgb kOutline{0, 0, 0};

struct PictureOptions {
  int size_px = 800;          // square image
  double margin = 0.05;       // the image spans [−(1+margin)R, (1+margin)R] on both axes
  bool show_wall = false;     // surface view: draw wall particles (they would hide the bed)
  int small_species = 0;      // species ids, as in dem/tumbler/filling.hpp
  int large_species = 1;
};

// Maps physical coordinates (metres, horizontal a = x, vertical b = y or z) to pixels: pixel
// (col, row) covers a square whose centre is at a = −h + (col + ½)·s, b = h − (row + ½)·s, with
// h = (1 + margin) R and s = 2h / size. Tests use it to find where a particle must appear.
struct ImageFrame {
  double half_width;  // h [m]
  int size;           // pixels per side
  double pixel() const { return 2.0 * half_width / size; }
  double a_of(int col) const { return -half_width + (col + 0.5) * pixel(); }
  double b_of(int row) const { return half_width - (row + 0.5) * pixel(); }
  int col_of(double a) const { return static_cast<int>(std::floor((a + half_width) / pixel())); }
  int row_of(double b) const { return static_cast<int>(std::floor((half_width - b) / pixel())); }
};
ImageFrame picture_frame(double tumbler_radius, const PictureOptions& opt = {});

// The surface pattern seen along gravity (looking down −z onto the x–y plane; x, the rotation
// axis, to the right, y up), particles drawn in order of increasing z so the topmost show,
// shaded as spheres. Wall particles omitted unless opt.show_wall. Paper Fig. 2.
void surface_view_png(const std::string& path, const Particles& p, double tumbler_radius,
                      const PictureOptions& opt = {});

// The vertical plane y = y0 through the axis (x to the right, z up): each particle cut by the
// plane drawn as its exact section, a disc of radius √(r² − (y − y0)²); the tumbler's section
// (radius √(R² − y0²)) outlined. Paper Figs. 5 and 8.
void cross_section_png(const std::string& path, const Particles& p, double tumbler_radius,
                       double y0 = 0.0, const PictureOptions& opt = {});

// Curves y(t) by gnuplot (pngcairo, else png). Throws std::runtime_error if gnuplot is missing or
// fails, with its message. Paper Fig. 6.
using Curves = std::vector<std::pair<std::string, std::vector<double>>>;
void plot_series_png(const std::string& path, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<double>& t,
                     const Curves& curves);
// Axial concentration profiles of both species against x [mm]. Paper Fig. 4.
void plot_profiles_png(const std::string& path, const std::vector<double>& x,
                       const std::vector<double>& c_small, const std::vector<double>& c_large,
                       const std::string& title = "axial concentration profiles");

// Paths (a(s), b(s)) by gnuplot, each with its own points: solid or dashed lines, markers '×'
// (start) and '○' (end), optionally equal scales on both axes. Averaged trajectories (paper
// Figs. 9, 10) and the pipeline's comparison plots. An empty label draws without a key entry.
struct PlotPath {
  std::string label;
  std::vector<double> a, b;
  Rgb colour{0, 0, 0};
  bool dashed = false, points = false;  // points: draw the samples as small dots, no line
};
struct PlotMarker {
  double a = 0, b = 0;
  Rgb colour{0, 0, 0};
  bool cross = true;  // × (start); false: ○ (end of the first pass)
};
void plot_paths_png(const std::string& path, const std::string& title, const std::string& xlabel,
                    const std::string& ylabel, const std::vector<PlotPath>& paths,
                    const std::vector<PlotMarker>& markers = {}, bool equal_axes = false,
                    bool log_x = false);

// RGB8 image I/O (row-major, 3 bytes a pixel), also used by the tests to decode what was drawn.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  Rgb at(int col, int row) const {
    const auto k = 3 * (static_cast<std::size_t>(row) * width + col);
    return {rgb[k], rgb[k + 1], rgb[k + 2]};
  }
};
void write_png(const std::string& path, const Image& image);  // via path.tmp, renamed
Image read_png(const std::string& path);

}  // namespace dem
