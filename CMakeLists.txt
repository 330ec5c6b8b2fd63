cmake_minimum_required(VERSION 3.25)

project(condor
  VERSION 0.2.0
  DESCRIPTION "Predict tissue shape, cell alignment and tension in cell-laden gel molds (CONDOR model)"
  LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CONDOR_NATIVE "Optimise for this machine's CPU (-march=native); binaries are then not portable" OFF)
option(CONDOR_WERROR "Treat warnings in project code as errors" OFF)
option(CONDOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CONDOR_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(CONDOR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CONDOR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CondorCompileOptions)
include(CondorDependencies)
message(STATUS "condor: MPI scheduler for condor rank (CONDOR_MPI): ${CONDOR_MPI}")

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(designs)
add_subdirectory(cli)

if(CONDOR_BUILD_TESTS OR CONDOR_BUILD_BENCHMARKS OR CONDOR_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
