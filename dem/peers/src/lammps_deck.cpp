#include "dem/peers/lammps_deck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>

#include "dem/engine/species.hpp"
#include "dem/io/provenance.hpp"
#include "dem/peers/frame_series.hpp"
#include "dem/tumbler/scene.hpp"

namespace dem {

namespace {
// printf into a string (the deck's numbers carry all 17 digits).
std::string fmt(const char* f, ...) {
  va_list a, b;
  va_start(a, f);
  va_copy(b, a);
  std::string out(static_cast<std::size_t>(std::vsnprintf(nullptr, 0, f, a)), '\0');
  std::vsnprintf(out.data(), out.size() + 1, f, b);
  va_end(b);
  va_end(a);
  return out;
}

std::string header(const LammpsDeckInput& in, const char* what) {
  const Case& c = *in.c;
  return std::string(kLammpsScriptHeader) + " " + what + "\n" +
         fmt("# case %s (%s), bed %s; tumbler %s\n", c.name.c_str(), in.case_path.c_str(), in.bed_source.c_str(),
             build_info().git_revision.c_str());
}

std::string pair_coeff(const LammpsTypePair& p, const Case& c) {
  return fmt("hooke %.17g %.17g tangential linear_history %.17g 0 %.17g damping mass_velocity%s", p.kn, p.damping, p.kt,
             p.mu, c.contact.clamp_attraction ? " limit_damping" : "");
}

std::string pair_note(const LammpsTypePair& p) {
  return fmt("# m_eff %.5g-%.5g kg: tc %.6g-%.6g s, e %.5f-%.5f", p.m_eff_min, p.m_eff_max, p.tc_min, p.tc_max, p.e_min,
             p.e_max);
}

std::string data_file(const LammpsDeckInput& in) {
  const Case& c = *in.c;
  const Particles& bed = *in.bed;
  const std::size_t nwall = in.wall ? in.wall->size() : 0;
  const LammpsTyping& t = *in.typing;
  // Room for a particle pressed into the wall; one that leaves the box is lost, and the run stops.
  const double half = 1.1 * (c.radius + c.wall_particle_diameter + c.large.diameter * (1 + c.large.polydispersity));
  std::ostringstream o;
  o << kLammpsDataHeader << fmt(", case %s: %zu free particles + %zu wall particles\n\n", c.name.c_str(), bed.size(), nwall);
  o << fmt("%zu atoms\n%zu atom types\n\n", bed.size() + nwall, t.types.size());
  for (const char* axis : {"x", "y", "z"}) o << fmt("%.17g %.17g %slo %shi\n", -half, half, axis, axis);
  o << "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < bed.size(); ++i)
    o << fmt("%zu %d %.17g %.17g %.17g %.17g %.17g\n", i + 1, t.type_of[i], 2 * bed.radius[i], c.density, bed.x[i], bed.y[i],
             bed.z[i]);
  for (std::size_t k = 0; k < nwall; ++k) {
    const Particles& w = *in.wall;
    o << fmt("%zu %d %.17g %.17g %.17g %.17g %.17g\n", bed.size() + k + 1, t.wall_type, 2 * w.radius[k], kLammpsWallDensity,
             w.x[k], w.y[k], w.z[k]);
  }
  o << "\nVelocities\n\n";
  for (std::size_t i = 0; i < bed.size(); ++i)
    o << fmt("%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, bed.vx[i], bed.vy[i], bed.vz[i], bed.wx[i], bed.wy[i], bed.wz[i]);
  // The wall already turning at t = 0, as ours (start_rotation): v = ω x̂ × r, spin ω x̂.
  for (std::size_t k = 0; k < nwall; ++k) {
    const Particles& w = *in.wall;
    o << fmt("%zu 0 %.17g %.17g %.17g 0 0\n", bed.size() + k + 1, -c.omega() * w.z[k], c.omega() * w.y[k], c.omega());
  }
  return o.str();
}

std::string contacts_file(const LammpsDeckInput& in) {
  const Case& c = *in.c;
  const LammpsTyping& t = *in.typing;
  std::ostringstream o;
  o << header(in, "contacts (pair granular, one pair_coeff per type pair)");
  o << fmt("# Ours (docs/contact-model.md): F_n = k_n d - 2 gamma_n m_eff v_n, k_n = m_eff [(pi/tc)^2 + gamma_n^2] per contact,\n"
           "# gamma_n = -ln(e)/tc = %.10g 1/s (tc = %.6g s, e = %.6g); F_t = -k_s zeta, k_s = %.6g k_n, capped at mu F_n,\n"
           "# zeta rotated into the tangent plane. LAMMPS: hooke k_n eta_n0 with damping mass_velocity (eta_n0 m_eff v_n,\n"
           "# eta_n0 = 2 gamma_n), linear_history k_t with no tangential damping; k_n per type pair, from the geometric\n"
           "# mean of the reduced masses its contacts can have, so tc' = pi/sqrt(k_n/m_eff - gamma_n^2) and e' = exp(-gamma_n tc').\n",
           0.5 * t.pairs.front().damping, c.contact.collision_time, c.contact.restitution, c.contact.stiffness_ratio);
  o << "# " << describe_typing(t) << "\n";
  o << "# type species diameters [m] particles\n";
  for (const auto& a : t.types)
    o << fmt("#   %d %s %.10g-%.10g %zu\n", a.id, a.species == kSmall ? "small" : a.species == kLarge ? "large" : "wall",
             a.d_min, a.d_max, a.count);
  o << "pair_style granular\n";
  for (const auto& p : t.pairs) {
    if (p.b == 0) continue;  // the smooth wall's are in walls.lmp
    o << pair_note(p) << "\n" << fmt("pair_coeff %d %d ", p.a, p.b) << pair_coeff(p, c) << "\n";
  }
  if (t.wall_type)  // never used: the wall's particles are excluded from each other's lists
    o << fmt("pair_coeff %d %d hooke 0 0 tangential linear_history 0 0 0 damping mass_velocity\n", t.wall_type, t.wall_type);
  return o.str();
}

std::string walls_file(const LammpsDeckInput& in) {
  const Case& c = *in.c;
  const LammpsTyping& t = *in.typing;
  std::ostringstream o;
  o << header(in, c.wall == WallKind::smooth ? "the smooth wall, a rotating region" : "the rough wall, turned rigidly");
  o << fmt("variable omega equal %.17g\n", c.omega());
  o << "variable theta equal v_omega*time  # the wall's angle about +x [rad]\n";
  if (c.wall == WallKind::rough) {
    o << "# Its particles turn rigidly about +x, as ours (positions from the angle, velocity omega x r, spin omega):\n";
    o << fmt("group wall type %d\n", t.wall_type);
    o << fmt("fix wall_turns wall move rotate 0 0 0 1 0 0 %.17g\n", 60.0 / c.rpm);
    return o.str();
  }
  o << "# The sphere of radius R turning about +x: LAMMPS gives each contact the region's surface velocity omega x r.\n"
       "# One fix per type, each with its k_n against an infinite mass (m_eff = m_i).\n";
  for (const auto& p : t.pairs) {
    if (p.b != 0) continue;
    o << pair_note(p) << "\n";
    o << fmt("group type_%d type %d\n", p.a, p.a);
    o << fmt("region wall_%d sphere 0 0 0 %.17g side in rotate v_theta 0 0 0 1 0 0\n", p.a, c.radius);
    o << fmt("fix wall_%d type_%d wall/gran/region granular ", p.a, p.a) << pair_coeff(p, c) << fmt(" region wall_%d\n", p.a);
  }
  return o.str();
}

std::string input_file(const LammpsDeckInput& in, std::uint64_t stride, std::uint64_t steps) {
  const Case& c = *in.c;
  const LammpsTyping& t = *in.typing;
  const int free_types = t.wall_type ? t.wall_type - 1 : static_cast<int>(t.types.size());
  const SampleSteps k = sample_steps(c);
  std::ostringstream o;
  o << header(in, "the run");
  o << "# Run it in this folder (docs/scaling-out.md):\n"
       "#   mpirun -np 2 lmp -in tumbler.in [-var seconds S] [-var steps N] [-var dump_every N] [-var wall_dump_every N]\n"
       "# then: tumbler import-lammps tumbler.dump --case CASE --out RUN.h5\n";
  o << fmt("# Step 0 is the start of rotation. Frames every %llu steps = %.6g s: the run's drift tracker observes every\n"
           "# %.6g s, its series every %.6g s, profiles every %.6g s, snapshots every %.6g s (all multiples of it).\n",
           static_cast<unsigned long long>(stride), static_cast<double>(stride) * c.dt(),
           static_cast<double>(k.drift) * c.dt(), c.series_interval, c.profile_interval, c.snapshot_interval);
  o << fmt("variable seconds index %.17g\n", c.duration);
  o << fmt("variable dump_every index %llu\n", static_cast<unsigned long long>(stride));
  o << "variable dump_file index tumbler.dump\n";
  if (t.wall_type) o << "variable wall_dump_every index 0  # > 0: also the wall's particles, to wall.dump\n";
  o << "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n";
  o << "processors * 1 1  # ranks split along the axis\n";
  o << "read_data bed.data\n";
  o << fmt("group free type 1:%d\n", free_types);
  if (t.wall_type) o << fmt("group wall type %d\n", t.wall_type);
  o << fmt("neighbor %.17g bin\n", settings_of(c).skin);
  o << "neigh_modify every 1 delay 0 check yes";
  if (t.wall_type) o << fmt(" exclude type %d %d", t.wall_type, t.wall_type);
  o << "\ninclude contacts.lmp\n";
  o << fmt("timestep %.17g  # tc/%.6g\n", c.dt(), c.dt_ratio);
  o << "fix integrate free nve/sphere\nfix gravity free gravity 9.81 vector 0 0 -1\n";
  o << "include walls.lmp\n";
  o << "compute ke free ke\n";
  o << "thermo_style custom step time atoms c_ke v_theta cpu\n";
  o << "thermo_modify lost error norm no flush yes\n";
  o << fmt("thermo %llu\n", static_cast<unsigned long long>(k.series * std::max<std::uint64_t>(1, (1000 + k.series - 1) / k.series)));
  o << "dump frames free custom ${dump_every} ${dump_file} id type diameter mass x y z vx vy vz omegax omegay omegaz\n";
  o << "dump_modify frames sort id format float %.10g time yes\n";
  if (t.wall_type)
    o << "if \"${wall_dump_every} > 0\" then &\n"
         "  \"dump wall_frames wall custom ${wall_dump_every} wall.dump id type diameter mass x y z vx vy vz omegax omegay omegaz\" &\n"
         "  \"dump_modify wall_frames sort id format float %.12g time yes\"\n";
  o << fmt("variable steps index $(round(v_seconds/dt))  # %llu for the case's %.6g s\n", static_cast<unsigned long long>(steps),
           c.duration);
  o << "run ${steps}\n";
  return o.str();
}
}  // namespace

LammpsDeck make_lammps_deck(const LammpsDeckInput& in) {
  LammpsDeck d;
  d.stride = sample_steps(*in.c).stride();
  d.steps = static_cast<std::uint64_t>(std::llround(in.c->duration / in.c->dt()));
  d.data = data_file(in);
  d.contacts = contacts_file(in);
  d.walls = walls_file(in);
  d.input = input_file(in, d.stride, d.steps);
  return d;
}

}  // namespace dem
