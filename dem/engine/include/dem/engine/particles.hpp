// Particle storage as a structure of arrays: each quantity is one contiguous array, so the
// force and integration loops stream through memory (the performance work builds on this).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/engine/vec3.hpp"

namespace dem {

struct Particles {
  std::vector<double> x, y, z;      // position [m]
  std::vector<double> vx, vy, vz;   // velocity [m/s]
  std::vector<double> wx, wy, wz;   // angular velocity [rad/s]
  std::vector<double> fx, fy, fz;   // force of the current step [N]
  std::vector<double> tx, ty, tz;   // torque of the current step [N m]
  std::vector<double> radius;       // [m]
  std::vector<double> mass;         // [kg]
  std::vector<double> inv_mass;     // 1/m; 0 for a fixed particle (infinite mass)
  std::vector<double> inv_inertia;  // 1/I with I = 2/5 m r² (solid sphere); 0 when fixed
  std::vector<std::int32_t> species;

  std::size_t size() const { return radius.size(); }

  // Appends a free solid sphere of the given density at rest; returns its index.
  std::size_t add(const Vec3& position, double radius_m, double density, int species_id = 0);
  // Appends a fixed particle (infinite mass) moving with the given constant velocity.
  std::size_t add_fixed(const Vec3& position, double radius_m, const Vec3& velocity = {},
                        int species_id = -1);

  bool fixed(std::size_t i) const { return inv_mass[i] == 0.0; }
  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 spin(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  Vec3 torque(std::size_t i) const { return {tx[i], ty[i], tz[i]}; }
  void set_position(std::size_t i, const Vec3& p) { x[i] = p.x; y[i] = p.y; z[i] = p.z; }
  void set_velocity(std::size_t i, const Vec3& v) { vx[i] = v.x; vy[i] = v.y; vz[i] = v.z; }
  void set_spin(std::size_t i, const Vec3& w) { wx[i] = w.x; wy[i] = w.y; wz[i] = w.z; }

  double inertia(std::size_t i) const { return 0.4 * mass[i] * radius[i] * radius[i]; }
  // Translational plus rotational kinetic energy of the free particles [J].
  double kinetic_energy() const;
  // Reorders every array so that particle k becomes the old particle order[k].
  void permute(const std::vector<std::size_t>& order);
};

}  // namespace dem
