// `tumbler verify <suite>`: verification cases with analytic references; non-zero exit on a miss.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "verify_reduced.hpp"
#include "verify/contact_cases.hpp"

namespace app {

void add_verify_command(CLI::App& root) {
  auto* verify_cmd = root.add_subcommand("verify", "Run a verification suite");
  verify_cmd->require_subcommand(1);

  struct Options {
    bool json = false, convergence = false;
    std::vector<std::string> faults;
    int phases = 32;
  };
  auto o = std::make_shared<Options>();
  auto* contact = verify_cmd->add_subcommand("contact", "DEM contact core against analytic results");
  contact->add_flag("--json", o->json, "print the report as JSON");
  contact->add_option("--inject-fault", o->faults,
                      "break the physics on purpose (gamma-sign, mass-not-reduced, "
                      "history-not-rotated, no-coulomb-cap, wall-velocity-ignored)");
  contact->add_option("--phases", o->phases, "contact-onset phases per step")->check(CLI::Range(1, 4096));
  contact->add_flag("--convergence", o->convergence,
                    "print the error in e and contact time against collision_time/dt instead");
  contact->callback([o] {
    verify::ContactOptions opt;
    for (const auto& f : o->faults) dem::inject_fault(opt.faults, f);
    opt.phases = o->phases;
    if (o->convergence) {
      for (double e : {0.87, 1.0}) {
        verify::print_convergence(std::cout, verify::convergence_study(e, o->phases, opt.faults), e);
        std::cout << "\n";
      }
      return;
    }
    const auto report = verify::run_contact_cases(opt);
    if (o->json) report.print_json(std::cout);
    else report.print_table(std::cout);
    if (report.failures() > 0) exit_code() = 1;
  });
  add_verify_reduced(*verify_cmd);
  add_verify_agreement(*verify_cmd);
}

}  // namespace app
