// `tumbler geometry`: the geometric reference for a fill — the segregation index of perfect
// three-band segregation (paper eq. 1 applied to pure bands; about 0.41 at 50 % fill) and the
// bed's axial extent — from the reduced model's bed geometry (reduced/geometry.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "json_output.hpp"
#include "reduced/geometry.hpp"

namespace app {

void add_geometry_command(CLI::App& root) {
  struct Options {
    double fill = 0.5, radius = 0.07, large_fraction = 0.5;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand(
      "geometry", "Perfect-segregation index and axial extent of the bed for a fill");
  cmd->add_option("--fill", o->fill, "fill fraction f of the sphere, in (0, 1)")
      ->required()
      ->check(CLI::Range(1e-9, 1.0 - 1e-9));
  cmd->add_option("--radius", o->radius, "tumbler radius R [m] (I does not depend on it)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--large-fraction", o->large_fraction,
                  "share phi of the bed volume that is large particles, in (0, 1)")
      ->check(CLI::Range(1e-9, 1.0 - 1e-9));
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o] {
    const reduced::Bed bed = reduced::make_bed(o->radius, o->fill);
    // LSL: large bands at the poles; SLS: small at the poles, i.e. LSL of the other species
    // with the sign of eq. (1) reversed.
    const double lsl = reduced::perfect_segregation_index(bed, o->large_fraction);
    const double sls = -reduced::perfect_segregation_index(bed, 1.0 - o->large_fraction);
    const std::pair<const char*, double> rows[] = {
        {"fill", o->fill},
        {"radius_m", o->radius},
        {"large_fraction", o->large_fraction},
        {"surface_height_m", bed.surface_height},
        {"x_end_m", bed.x_end},
        {"x_bed_m", bed.x_bed},
        {"i_lsl", lsl},
        {"i_sls", sls},
    };
    if (o->json) {
      Json j;
      for (const auto& [k, v] : rows) j[k] = v;
      print_json(j);
      return;
    }
    std::printf("bed of a sphere R = %.4g m filled to f = %.4g (large share %.4g)\n", o->radius,
                o->fill, o->large_fraction);
    std::printf("  free surface at h = %+.6g m from the centre\n", bed.surface_height);
    std::printf("  free surface reaches |x| < %.6g m; solids reach |x| < %.6g m\n", bed.x_end,
                bed.x_bed);
    std::printf("  perfect LSL (large at the poles):  I = %+.6f\n", lsl);
    std::printf("  perfect SLS (small at the poles):  I = %+.6f\n", sls);
  });
}

}  // namespace app
