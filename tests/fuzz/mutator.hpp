// Deterministic mutations of text inputs for the fuzz driver: the same seed gives the same inputs
// on every machine and compiler (own generator, no std::uniform_*_distribution, whose output is the
// library's; and at most one draw per expression, as the order of arguments is unspecified).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fuzz {

// splitmix64: small, fast, fully specified.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next();
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }

 private:
  std::uint64_t s_;
};

// One to four stacked mutations of `seed`: bit flips, byte inserts and deletes, lines duplicated,
// swapped, dropped or spliced in from `others`, numbers replaced by extremes (1e308, -0, nan,
// 0x10, huge integers, ...), values emptied or replaced by unicode, truncation.
std::string mutate(const std::string& seed, const std::vector<std::string>& others, Rng& rng);

// A `--set section.key=value` for a case file: a key of `seed` (or a broken one) with a hostile value.
std::string mutate_assignment(const std::string& seed, Rng& rng);

}  // namespace fuzz
