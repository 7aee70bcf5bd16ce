// libFuzzer entry (clang -fsanitize=fuzzer; tests/fuzz/README.md): every input through both parsers.
// A broken contract aborts, so libFuzzer saves the input as a crash.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_inputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    fuzz::check_one(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const fuzz::InternalError& e) {
    std::fprintf(stderr, "fuzz: INTERNAL ERROR: %s\n", e.what());
    std::abort();
  }
  return 0;
}
