// Velocity Verlet, one component at a time (paper Sec. II B): half a kick v += (Δt/2)(F/m + g),
// ω += (Δt/2) T/I, then a drift x += Δt v. Every integration loop of Simulation (the plain kick,
// the drift, and the fused kick–kick–drift) is written with these, so all of them do the same
// operations in the same order and give the same bits.
#pragma once

namespace dem {

// The velocity change of half a kick: h (f / m + g), with h = Δt/2 and inv_m = 1/m.
inline double half_kick(double h, double f, double inv_m, double g) { return h * (f * inv_m + g); }

// The spin change of half a kick: h T / I.
inline double half_kick_spin(double h, double torque, double inv_i) { return h * torque * inv_i; }

// The position after a drift of dt at velocity v.
inline double drifted(double x, double dt, double v) { return x + dt * v; }

}  // namespace dem
