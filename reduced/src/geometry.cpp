#include "reduced/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "reduced/gsl_util.hpp"
#include "validation.hpp"

namespace reduced {

using std::numbers::pi;

Bed make_bed(double radius_m, double fill) {
  require_positive("radius", radius_m, "m");
  require_open_unit("fill", fill);
  // Volume of the sphere below z = h: π(R + h)²(2R − h)/3 (spherical cap of height R + h).
  auto fill_of = [](double eta) { return (1.0 + eta) * (1.0 + eta) * (2.0 - eta) / 4.0; };
  const double eta = gsl::find_root([&](double e) { return fill_of(e) - fill; }, -1.0, 1.0, 1e-15,
                                    "free-surface height from fill");
  Bed bed;
  bed.radius = radius_m;
  bed.fill = fill;
  bed.surface_height = eta * radius_m;
  bed.x_end = radius_m * std::sqrt(std::max(0.0, 1.0 - eta * eta));
  bed.x_bed = eta >= 0.0 ? radius_m : bed.x_end;
  return bed;
}

double slice_radius(const Bed& bed, double x) {
  return std::sqrt(std::max(0.0, bed.radius * bed.radius - x * x));
}

double surface_half_chord(const Bed& bed, double x) {
  const double rho = slice_radius(bed, x), h = bed.surface_height;
  return std::sqrt(std::max(0.0, rho * rho - h * h));
}

double bed_area(const Bed& bed, double x) {
  const double rho = slice_radius(bed, x), h = bed.surface_height;
  if (h >= rho) return pi * rho * rho;
  if (h <= -rho) return 0.0;
  // Circular segment below the chord z = h of a disc of radius ρ.
  return rho * rho * std::acos(-h / rho) + h * std::sqrt(rho * rho - h * h);
}

double inert_area(const Bed& bed, double x) {
  const double h = bed.surface_height;
  if (h <= 0.0) return 0.0;
  const double rho = slice_radius(bed, x);
  return rho <= h ? pi * rho * rho : pi * h * h;
}

double active_area(const Bed& bed, double x) {
  return std::max(0.0, bed_area(bed, x) - inert_area(bed, x));
}

double bed_volume(const Bed& bed) {
  return bed.fill * 4.0 * pi * std::pow(bed.radius, 3) / 3.0;
}

double active_volume(const Bed& bed) {
  return 2.0 * gsl::integrate([&](double x) { return active_area(bed, x); }, 0.0, bed.x_end);
}

double rotation_pass_period(const Bed& bed, double x, double omega) {
  require_positive("omega", omega, "rad/s");
  const double chord = surface_half_chord(bed, x);
  return 2.0 * active_area(bed, x) / (omega * chord * chord);
}

double perfect_segregation_index(const Bed& bed, double large_fraction) {
  require_open_unit("large-fraction", large_fraction);
  const double X = bed.x_bed;
  auto area = [&](double x) { return bed_area(bed, x); };
  const double half_volume = gsl::integrate(area, 0.0, X);
  // Large particles fill x* < |x| < X with volume φ·V on each side.
  auto outer_volume = [&](double xs) { return gsl::integrate(area, xs, X); };
  const double xs = gsl::find_root(
      [&](double s) { return outer_volume(s) - large_fraction * half_volume; }, 0.0, X,
      1e-14 * X, "perfect-segregation boundary x*");
  auto moment = [&](double a, double b) {
    return gsl::integrate([&](double x) { return x * bed_area(bed, x); }, a, b);
  };
  const double mean_large = moment(xs, X) / outer_volume(xs);
  const double mean_small = moment(0.0, xs) / (half_volume - outer_volume(xs));
  return (mean_large - mean_small) / bed.radius;
}

}  // namespace reduced
