// What a DEM run file says the reduced model's bed is (issue: a prediction from a 3.5 cm run must
// not silently use another radius): the case's radius, rotation rate and large volume share, and
// the achieved fill of its settled bed (what the pipeline predicts with, docs/agreement.md).
#pragma once

#include <optional>
#include <string>

namespace pipeline {

struct RunInputs {
  double radius_m = 0, fill = 0, fill_requested = 0, large_fraction = 0, rpm = 0;
};

// nullopt when `path` is not a run file (a CSV drift table, or an HDF5 one without a run's case);
// throws naming the file when a run file's case cannot be read or it has no achieved fill.
std::optional<RunInputs> read_run_inputs(const std::string& path);

// One reduced-model input resolved from an option and a run file: the run file's value unless
// the option was given; an option that disagrees with the file (relative 1e-9) is refused unless
// `override_file`, naming the option, both values and the file.
struct ResolvedInput {
  double value = 0;
  std::string from;  // "run file (case tumbler.radius_m)", "--radius", "--radius, overriding the run file's 0.035"
};
ResolvedInput resolve_input(const std::string& option, bool given, double option_value,
                            const std::optional<double>& file_value, const std::string& file_key,
                            const std::string& file, bool override_file);

}  // namespace pipeline
