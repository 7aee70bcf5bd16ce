// fuzz_inputs: the deterministic fuzz driver (works with any compiler; tests/fuzz/README.md).
//   fuzz_inputs CORPUS [--mutations N] [--seed S] [--failures DIR] [--show K]
// CORPUS holds case/ (TOML case files) and drift/ (drift-table CSV). Every seed file must be
// accepted; then N mutated inputs per folder go through check_case / check_drift (and one in eight
// case inputs is a mutated `--set` on a seed file instead). TUMBLER_FUZZ_MUTATIONS, when set,
// overrides N (for long runs). Exit status 1 if any input broke a parser's contract or a seed was
// refused; the offending inputs are written to DIR (default fuzz-failures).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_inputs.hpp"
#include "mutator.hpp"

namespace fs = std::filesystem;

namespace {

struct Counts {
  long tried = 0, refused = 0, accepted = 0, crashes = 0;
};

struct Seed {
  std::string path, text;
};

std::vector<Seed> read_seeds(const fs::path& dir) {
  std::vector<Seed> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      out.push_back({e.path().string(), text.str()});
    }
  std::sort(out.begin(), out.end(), [](const Seed& a, const Seed& b) { return a.path < b.path; });
  return out;
}

void save_failure(const fs::path& dir, const std::string& kind, long n, const std::string& input,
                  const std::string& what) {
  fs::create_directories(dir);
  const fs::path p = dir / (kind + "-" + std::to_string(n) + ".input");
  std::ofstream(p, std::ios::binary) << input;
  std::ofstream(p.string() + ".txt") << what << "\n";
  std::cerr << "fuzz " << kind << ": INTERNAL ERROR (input saved to " << p.string() << "): " << what << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string corpus;
  long mutations = 2000, show = 0;
  std::uint64_t seed = 1;
  fs::path failures = "fuzz-failures";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "fuzz_inputs: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--mutations") mutations = std::stol(value());
    else if (a == "--seed") seed = std::stoull(value());
    else if (a == "--failures") failures = value();
    else if (a == "--show") show = std::stol(value());
    else corpus = a;
  }
  if (const char* env = std::getenv("TUMBLER_FUZZ_MUTATIONS")) mutations = std::atol(env);
  if (corpus.empty() || mutations < 0) {
    std::cerr << "usage: fuzz_inputs CORPUS [--mutations N] [--seed S] [--failures DIR] [--show K]\n";
    return 2;
  }
  bool seeds_ok = true;
  Counts total;
  for (const std::string kind : {"case", "drift"}) {
    const auto seeds = read_seeds(fs::path(corpus) / kind);
    if (seeds.empty()) {
      std::cerr << "fuzz " << kind << ": no seed files in " << (fs::path(corpus) / kind).string() << "\n";
      return 2;
    }
    std::vector<std::string> texts;
    for (const auto& s : seeds) texts.push_back(s.text);
    fuzz::Rng rng(seed);
    Counts c;
    long shown = 0;
    // m < 0: the seeds themselves, which must be accepted.
    for (long m = -static_cast<long>(seeds.size()); m < mutations; ++m) {
      const bool is_seed = m < 0;
      const Seed& from = is_seed ? seeds[static_cast<std::size_t>(m + static_cast<long>(seeds.size()))]
                                 : seeds[rng.below(seeds.size())];
      const bool assignment = !is_seed && kind == "case" && rng.below(8) == 0;
      const std::string input = is_seed ? from.text
                                : assignment ? fuzz::mutate_assignment(from.text, rng)
                                             : fuzz::mutate(from.text, texts, rng);
      ++c.tried;
      try {
        const fuzz::Verdict v = assignment ? fuzz::check_override(from.path, input)
                                : kind == "case" ? fuzz::check_case(input)
                                                 : fuzz::check_drift(input);
        ++(v.accepted ? c.accepted : c.refused);
        if (is_seed && !v.accepted) {
          std::cerr << "fuzz " << kind << ": the seed " << from.path << " is refused: " << v.message << "\n";
          seeds_ok = false;
        }
        if (!v.accepted && shown < show) {
          ++shown;
          std::cout << "  refused: " << v.message.substr(0, 300) << "\n";
        }
      } catch (const fuzz::InternalError& e) {
        ++c.crashes;
        save_failure(failures, kind, m, assignment ? from.path + " --set " + input : input, e.what());
      }
    }
    std::printf("fuzz %s: %ld inputs tried (%zu seeds + %ld mutations, seed %llu), %ld refused, %ld accepted, %ld crashes\n",
                kind.c_str(), c.tried, seeds.size(), mutations, static_cast<unsigned long long>(seed), c.refused,
                c.accepted, c.crashes);
    total.tried += c.tried;
    total.refused += c.refused;
    total.accepted += c.accepted;
    total.crashes += c.crashes;
  }
  std::printf("fuzz total: %ld inputs tried, %ld refused, %ld accepted, %ld crashes\n", total.tried, total.refused,
              total.accepted, total.crashes);
  return total.crashes == 0 && seeds_ok ? 0 : 1;
}
