cmake_minimum_required(VERSION 3.25)
project(tumbler VERSION 0.1.0 LANGUAGES C CXX)

# Size segregation in a rotating spherical tumbler: DEM (dem/), reduced 1-D model (reduced/),
# verification cases (verify/), unit and property tests (tests/), one front end (app/tumbler).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(TUMBLER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TUMBLER_TESTS "Build the unit, property and verification tests" ON)
# The sanitizer preset runs only the fast tier: it need not build benchmarks or the longer tiers'
# test programs (they cost CI minutes under ASan).
option(TUMBLER_FAST_TIER_ONLY "Build only what the fast test tier runs" OFF)

# Warnings for our own targets only (imported targets keep their own flags).
add_library(tumbler_warnings INTERFACE)
target_compile_options(tumbler_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)
# Arithmetic: no contraction into FMA (a multiply-add rounds once, so sums would depend on the
# instruction set); no errno from sqrt and no trapping floating point (we never read errno or
# the FP exception flags; both let the pair kernel's selects run in SIMD lanes). With these the
# trajectories are bit-identical whatever TUMBLER_ARCH is (docs/performance.md).
set(TUMBLER_ARCH "x86-64-v3" CACHE STRING "-march for our targets (empty: the compiler's default)")
# TUMBLER_FMA (off): let GCC fuse a·b + c, for measuring what that costs in bits and gains in speed.
option(TUMBLER_FMA "contract a*b+c into FMA (other bits than the default build)" OFF)
set(TUMBLER_CONTRACT "$<IF:$<BOOL:${TUMBLER_FMA}>,-ffp-contract=fast,-ffp-contract=off>")
target_compile_options(tumbler_warnings INTERFACE ${TUMBLER_CONTRACT} -fno-math-errno -fno-trapping-math
  $<$<BOOL:${TUMBLER_ARCH}>:-march=${TUMBLER_ARCH}>)
if(TUMBLER_SANITIZE)
  target_compile_options(tumbler_warnings INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tumbler_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(SUNDIALS 6 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # every --json output
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# Build provenance (git revision, flags) is regenerated on every build: dem/io/cmake/provenance.cmake.

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(TumblerTesting)

add_subdirectory(h5)
add_subdirectory(dem)
add_subdirectory(reduced)
add_subdirectory(verify)
add_subdirectory(pipeline)
add_subdirectory(sweep)
add_subdirectory(app)

if(TUMBLER_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
