cmake_minimum_required(VERSION 3.22)
project(gabortrace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The layers are linked into the Python module (a shared object) as well as the executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Portable x86-64 baseline: no -march=native. Wider SIMD is chosen at run time
# (GCC target_clones in the noise kernels; Embree dispatches on its own).
# -ffp-contract=off: no silent FMA contraction, so every ISA path rounds alike.
# -fno-semantic-interposition: position-independent code (for the Python module) would
# otherwise let any exported function be replaced at load time, so GCC stopped inlining
# them into their callers (Bsdf::toLocal became a call per BSDF evaluation). Nothing here
# is meant to be interposed.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -ffp-contract=off -fno-semantic-interposition)

option(GABORTRACE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GABORTRACE_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(GABORTRACE_BUILD_FUZZERS "Build the libFuzzer targets (Clang; use scripts/fuzz.sh)" OFF)

include(cmake/Dependencies.cmake)

add_subdirectory(src)

if(GABORTRACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GABORTRACE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(GABORTRACE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
