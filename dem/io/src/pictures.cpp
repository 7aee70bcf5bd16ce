// Particle images: the surface view along gravity (paper Fig. 2) and the exact section by the
// vertical plane through the axis (Figs. 5, 8), rasterised by pixel-centre tests.
#include "dem/io/pictures.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace dem {

namespace {

class Canvas {
 public:
  Canvas(const ImageFrame& f) : frame_(f) {
    image_.width = image_.height = f.size;
    image_.rgb.resize(3 * static_cast<std::size_t>(f.size) * f.size);
    for (std::size_t k = 0; k < image_.rgb.size(); k += 3)
      std::copy(kBackground.begin(), kBackground.end(), image_.rgb.begin() + k);
  }
  void set(int col, int row, const Rgb& c) {
    if (col < 0 || row < 0 || col >= frame_.size || row >= frame_.size) return;
    const auto k = 3 * (static_cast<std::size_t>(row) * frame_.size + col);
    std::copy(c.begin(), c.end(), image_.rgb.begin() + k);
  }
  // Disc of radius r at (a, b); shade(q) scales the colour by the squared distance q = d²/r².
  template <class Shade>
  void disc(double a, double b, double r, const Rgb& colour, Shade shade) {
    const int c0 = std::max(0, frame_.col_of(a - r)), c1 = std::min(frame_.size - 1, frame_.col_of(a + r));
    const int r0 = std::max(0, frame_.row_of(b + r)), r1 = std::min(frame_.size - 1, frame_.row_of(b - r));
    bool any = false;
    for (int row = r0; row <= r1; ++row)
      for (int col = c0; col <= c1; ++col) {
        const double da = frame_.a_of(col) - a, db = frame_.b_of(row) - b;
        const double q = (da * da + db * db) / (r * r);
        if (q > 1.0) continue;
        set(col, row, scaled(colour, shade(q)));
        any = true;
      }
    if (!any) set(frame_.col_of(a), frame_.row_of(b), colour);  // smaller than a pixel
  }
  // A circle of radius r about the origin, about one pixel wide.
  void circle(double r, const Rgb& colour) {
    const double w = 0.75 * frame_.pixel();
    for (int row = 0; row < frame_.size; ++row)
      for (int col = 0; col < frame_.size; ++col)
        if (std::abs(std::hypot(frame_.a_of(col), frame_.b_of(row)) - r) < w) set(col, row, colour);
  }
  const Image& image() const { return image_; }

 private:
  static Rgb scaled(const Rgb& c, double s) {
    Rgb out;
    for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(std::lround(c[k] * s));
    return out;
  }
  ImageFrame frame_;
  Image image_;
};

bool is_wall(const Particles& p, std::size_t i) { return p.fixed(i) || p.species[i] < 0; }

Rgb colour_of(const Particles& p, std::size_t i, const PictureOptions& opt) {
  if (is_wall(p, i)) return kWallColour;
  if (p.species[i] == opt.large_species) return kLargeColour;
  if (p.species[i] == opt.small_species) return kSmallColour;
  return kWallColour;
}

void check_inputs(const std::string& path, double radius, const PictureOptions& opt) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument(path + ": tumbler radius must be > 0");
  if (opt.size_px < 16 || opt.size_px > 8192)
    throw std::invalid_argument(path + ": picture size must be 16 to 8192 pixels");
}

}  // namespace

ImageFrame picture_frame(double tumbler_radius, const PictureOptions& opt) {
  return {(1.0 + opt.margin) * tumbler_radius, opt.size_px};
}

void surface_view_png(const std::string& path, const Particles& p, double tumbler_radius,
                      const PictureOptions& opt) {
  check_inputs(path, tumbler_radius, opt);
  Canvas canvas(picture_frame(tumbler_radius, opt));
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p.z[a] < p.z[b]; });
  // Sphere shading: flat colour over the inner 87 % of the radius, darker towards the rim, so
  // neighbouring particles stay distinct and the true colour is unambiguous.
  auto sphere = [](double q) { return std::min(1.0, 0.6 + 0.8 * std::sqrt(1.0 - q)); };
  for (std::size_t i : order) {
    if (is_wall(p, i) && !opt.show_wall) continue;
    canvas.disc(p.x[i], p.y[i], p.radius[i], colour_of(p, i, opt), sphere);
  }
  canvas.circle(tumbler_radius, kOutline);
  write_png(path, canvas.image());
}

void cross_section_png(const std::string& path, const Particles& p, double tumbler_radius,
                       double y0, const PictureOptions& opt) {
  check_inputs(path, tumbler_radius, opt);
  if (!(std::abs(y0) < tumbler_radius))
    throw std::invalid_argument(path + ": section plane y0 must lie inside the tumbler");
  Canvas canvas(picture_frame(tumbler_radius, opt));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dy = p.y[i] - y0;
    const double r2 = p.radius[i] * p.radius[i] - dy * dy;
    if (r2 <= 0.0) continue;  // not cut by the plane
    canvas.disc(p.x[i], p.z[i], std::sqrt(r2), colour_of(p, i, opt), [](double) { return 1.0; });
  }
  canvas.circle(std::sqrt(tumbler_radius * tumbler_radius - y0 * y0), kOutline);
  write_png(path, canvas.image());
}

}  // namespace dem
