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
# Off under the sanitizers: an instrumented extension cannot be loaded into a plain python3.
if(CONDOR_SANITIZE)
  set(condor_python_default OFF)
else()
  set(condor_python_default ON)
endif()
option(CONDOR_PYTHON "Build the Python module condor (pybind11, cli/python)" ${condor_python_default})

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CondorCompileOptions)
include(CondorDependencies)
message(STATUS "condor: MPI scheduler for condor rank (CONDOR_MPI): ${CONDOR_MPI}")
message(STATUS "condor: Python module (CONDOR_PYTHON): ${CONDOR_PYTHON}")

# condor's libraries: linked by the command line and the Python module, installed when shared.
set(CONDOR_LIBRARY_TARGETS condor_core condor_geometry condor_designs_format
    condor_designs_outputs condor_designs_run condor_designs_studies condor_designs_family
    condor_designs_optimize)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(designs)
add_subdirectory(cli)

# The sample designs, assays and the Slurm script: <prefix>/share/condor, where the installed
# condor and the Python package look for them.
install(DIRECTORY share/designs share/assays share/slurm
        DESTINATION ${CMAKE_INSTALL_DATADIR}/condor COMPONENT runtime)
# The libraries, when they are shared (assimp's and OpenVDB's CMake configs turn
# BUILD_SHARED_LIBS on): in a private folder, <prefix>/lib/condor, found through the RPATH of
# the binary and of the Python module.
set(CONDOR_INSTALL_PRIVATE_LIBDIR ${CMAKE_INSTALL_LIBDIR}/condor)
get_target_property(condor_core_type condor_core TYPE)
if(condor_core_type STREQUAL "SHARED_LIBRARY")
  # RUNPATH applies to an object's own dependencies only: each library finds its siblings.
  set_target_properties(${CONDOR_LIBRARY_TARGETS} PROPERTIES
    INSTALL_RPATH "$ORIGIN")
  install(TARGETS ${CONDOR_LIBRARY_TARGETS}
          LIBRARY DESTINATION ${CONDOR_INSTALL_PRIVATE_LIBDIR} COMPONENT runtime)
  # The STEP/IGES reader that libcondor_geometry.so opens from its own folder (geometry/).
  install(TARGETS condor_cad_reader
          LIBRARY DESTINATION ${CONDOR_INSTALL_PRIVATE_LIBDIR} COMPONENT runtime)
  set_target_properties(condor PROPERTIES
    INSTALL_RPATH "$ORIGIN/../${CONDOR_INSTALL_PRIVATE_LIBDIR}")
  if(CONDOR_PYTHON)
    file(RELATIVE_PATH condor_module_to_libs /${CONDOR_PYTHON_INSTALL_DIR}/condor
         /${CONDOR_INSTALL_PRIVATE_LIBDIR})
    set_target_properties(condor_python PROPERTIES INSTALL_RPATH "$ORIGIN/${condor_module_to_libs}")
  endif()
endif()
include(CondorPackaging)

if(CONDOR_BUILD_TESTS OR CONDOR_BUILD_BENCHMARKS OR CONDOR_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
