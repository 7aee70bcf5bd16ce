// A valid case file for the tests to break one key at a time.
#pragma once

#include <stdexcept>
#include <string>

namespace io_test {

inline const char* kValidCase = R"(# a valid scene for the tests
[case]
name = "test-scene"

[tumbler]
radius_m = 0.035
fill = 0.3
rpm = 15
wall = "smooth"
mu_wall = 0.7

[particles]
density = 1308
mu = 0.7

[particles.small]
d_mm = 2
polydispersity = 0.05
volume_share = 0.5

[particles.large]
d_mm = 4
polydispersity = 0.05
volume_share = 0.5

[contact]
collision_time_s = 1e-4
restitution = 0.87
dt_ratio = 50

[run]
settle_s = 0.5
duration_s = 10
seed = 7

[output]
series_interval_s = 0.01
profile_interval_s = 1
snapshot_interval_s = 5
)";

// The valid case with the first occurrence of `from` replaced by `to`; throws if absent, so a
// test never silently checks the unmodified file.
inline std::string with(const std::string& from, const std::string& to,
                        std::string text = kValidCase) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test case text lacks: " + from);
  return text.replace(at, from.size(), to);
}

}  // namespace io_test
