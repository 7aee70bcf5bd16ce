// `tumbler collide`: one isolated collision, for scripted checks of the contact law.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "json_output.hpp"
#include "verify/collision.hpp"

namespace app {

void add_collide_command(CLI::App& root) {
  struct Options {
    double d1_mm = 2.0, d2_mm = 2.0, e = 0.87, mu = 0.7, tc = 1e-4, dt_ratio = 50.0, v = 1.0;
    double angle = 0.0, phase = 0.0, ks_ratio = 2.0 / 7.0, spin = 0.0, density = 1308.0;
    std::string wall = "none", tangential = "cundall-strack";
    bool clamp = false, json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand("collide", "One isolated collision through the DEM engine");
  cmd->add_option("--d1-mm", o->d1_mm, "diameter of the moving particle [mm]")->check(CLI::PositiveNumber);
  cmd->add_option("--d2-mm", o->d2_mm, "diameter of the second particle [mm]")->check(CLI::PositiveNumber);
  cmd->add_option("--wall", o->wall, "collide with a wall instead: none | flat | sphere")
      ->check(CLI::IsMember({"none", "flat", "sphere"}));
  cmd->add_option("--e", o->e, "restitution coefficient")->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--mu", o->mu, "friction coefficient")->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--tc", o->tc, "collision time [s]")->check(CLI::PositiveNumber);
  cmd->add_option("--dt-ratio", o->dt_ratio, "collision time / time step")->check(CLI::Range(1.0, 1e5));
  cmd->add_option("--v", o->v, "impact speed [m/s]")->check(CLI::PositiveNumber);
  cmd->add_option("--angle-deg", o->angle, "impact angle from the normal [deg]")->check(CLI::Range(0.0, 89.9));
  cmd->add_option("--phase", o->phase, "contact onset within a step, in [0, 1)")->check(CLI::Range(0.0, 0.999999));
  cmd->add_option("--ks-ratio", o->ks_ratio, "tangential / normal stiffness")->check(CLI::NonNegativeNumber);
  cmd->add_option("--spin", o->spin, "initial spin about the axis normal to the impact plane [rad/s]");
  cmd->add_option("--density", o->density, "particle density [kg/m^3]")->check(CLI::PositiveNumber);
  cmd->add_option("--tangential", o->tangential, "cundall-strack | literal-sign")
      ->check(CLI::IsMember({"cundall-strack", "literal-sign"}));
  cmd->add_flag("--clamp", o->clamp, "forbid attractive normal force (F_n >= 0)");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o] {
    verify::CollisionSetup s;
    s.d1 = o->d1_mm * 1e-3;
    s.d2 = o->d2_mm * 1e-3;
    s.target = o->wall == "flat" ? verify::Target::flat_wall
               : o->wall == "sphere" ? verify::Target::sphere_wall : verify::Target::particle;
    s.contact.restitution = o->e;
    s.contact.collision_time = o->tc;
    s.contact.stiffness_ratio = o->ks_ratio;
    s.contact.clamp_attraction = o->clamp;
    s.contact.tangential = o->tangential == "literal-sign" ? dem::TangentialModel::literal_sign
                                                           : dem::TangentialModel::cundall_strack;
    s.mu = o->mu;
    s.dt_ratio = o->dt_ratio;
    s.speed = o->v;
    s.angle_deg = o->angle;
    s.onset_phase = o->phase;
    s.spin = o->spin;
    s.density = o->density;
    const auto r = verify::collide(s);
    const std::pair<const char*, double> rows[] = {
        {"restitution", r.restitution},
        {"contact_time_s", r.contact_time},
        {"force_time_s", r.force_time},
        {"tangential_restitution", r.tangential_restitution},
        {"spin_after_rad_s", r.spin_after},
        {"tangential_velocity_change_m_s", r.tangential_velocity_change},
        {"normal_impulse_plus_N_s", r.normal_impulse_plus},
        {"max_overlap_m", r.max_overlap},
        {"kinetic_energy_before_J", r.kinetic_before},
        {"kinetic_energy_after_J", r.kinetic_after},
    };
    if (o->json) {
      Json j;
      for (const auto& [k, v] : rows) j[k] = v;
      j["steps"] = r.steps;
      print_json(j);
    } else {
      for (const auto& [k, v] : rows) std::printf("%-32s %.10g\n", k, v);
      std::printf("%-32s %llu\n", "steps", static_cast<unsigned long long>(r.steps));
    }
  });
}

}  // namespace app
