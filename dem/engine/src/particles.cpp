#include "dem/engine/particles.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dem {

namespace {
void push_common(Particles& p, const Vec3& pos, const Vec3& vel, double r, double m, double im,
                 double ii, int s) {
  p.x.push_back(pos.x); p.y.push_back(pos.y); p.z.push_back(pos.z);
  p.vx.push_back(vel.x); p.vy.push_back(vel.y); p.vz.push_back(vel.z);
  for (auto* a : {&p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz}) a->push_back(0.0);
  p.radius.push_back(r);
  p.mass.push_back(m);
  p.inv_mass.push_back(im);
  p.inv_inertia.push_back(ii);
  p.species.push_back(s);
}
}  // namespace

std::size_t Particles::add(const Vec3& position, double r, double density, int species_id) {
  if (!(r > 0.0) || !std::isfinite(r))
    throw std::invalid_argument("particle radius = " + std::to_string(r) + " m: must be > 0");
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument("density = " + std::to_string(density) + " kg/m^3: must be > 0");
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  push_common(*this, position, {}, r, m, 1.0 / m, 1.0 / (0.4 * m * r * r), species_id);
  return size() - 1;
}

std::size_t Particles::add_fixed(const Vec3& position, double r, const Vec3& velocity,
                                 int species_id) {
  if (!(r > 0.0) || !std::isfinite(r))
    throw std::invalid_argument("particle radius = " + std::to_string(r) + " m: must be > 0");
  push_common(*this, position, velocity, r, INFINITY, 0.0, 0.0, species_id);
  return size() - 1;
}

void Particles::permute(const std::vector<std::size_t>& order) {
  if (order.size() != size()) throw std::invalid_argument("Particles::permute: order has the wrong size");
  auto apply = [&](auto& a) {
    auto b = a;
    for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
    a = std::move(b);
  };
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inv_mass, &inv_inertia})
    apply(*a);
  apply(species);
}

double Particles::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (fixed(i)) continue;
    e += 0.5 * mass[i] * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    e += 0.5 * inertia(i) * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]);
  }
  return e;
}

}  // namespace dem
