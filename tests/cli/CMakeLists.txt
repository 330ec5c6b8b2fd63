# Integration tests: the real `condor` binary on every sample design (share/designs) at a coarse
# lattice spacing (--l0), checked by independent readers (python3 + meshio; tests/cli/*.py).
# Debian's python3-meshio lives in /usr/bin/python3's dist-packages: prefer that interpreter.
find_program(CONDOR_PYTHON3 NAMES python3 HINTS /usr/bin NO_CACHE)
set(meshio_ok FALSE)
if(CONDOR_PYTHON3)
  execute_process(COMMAND ${CONDOR_PYTHON3} -c "import meshio, numpy"
                  RESULT_VARIABLE meshio_status OUTPUT_QUIET ERROR_QUIET)
  if(meshio_status EQUAL 0)
    set(meshio_ok TRUE)
  endif()
endif()
if(NOT meshio_ok)
  # A missing reader must not silently drop the integration tests.
  message(FATAL_ERROR "the integration tests need python3 with meshio and numpy: "
                      "apt-get install python3-meshio python3-numpy (or scripts/install-deps.sh), "
                      "or configure with -DCONDOR_BUILD_TESTS=OFF")
endif()

set(samples ${PROJECT_SOURCE_DIR}/share/designs)
# design : l0 (µm) giving a few thousand cells, so that each run takes seconds.
set(cli_runs
  well-96:300 well-24:1000 pillar:400 pillar-inward:400 pillar-tabs:400 pillar-single:400
  i-shape:400 i-shape-inward:400 i-shape-narrow-clamps:400 dog-bone:300)
foreach(entry IN LISTS cli_runs)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 design)
  list(GET parts 1 l0)
  add_test(NAME cli_run_${design}
           COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_run.py $<TARGET_FILE:condor>
                   ${samples}/${design}/${design}.toml ${l0}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${design})
  set_tests_properties(cli_run_${design} PROPERTIES TIMEOUT 600 LABELS integration)
endforeach()

add_test(NAME cli_run_bad_designs
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_designs.py
                 $<TARGET_FILE:condor> ${samples}/well-96/cavity.stl 400
                 ${CMAKE_CURRENT_BINARY_DIR}/work/bad-designs)
set_tests_properties(cli_run_bad_designs PROPERTIES TIMEOUT 600 LABELS integration)

add_test(NAME cli_generate_pillar_family
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_generate.py
                 $<TARGET_FILE:condor> ${samples}/pillar/pillar-family.toml 400
                 ${CMAKE_CURRENT_BINARY_DIR}/work/generate)
set_tests_properties(cli_generate_pillar_family PROPERTIES TIMEOUT 600 LABELS integration)

add_test(NAME cli_optimize_strip_family
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_optimize.py
                 $<TARGET_FILE:condor> ${CMAKE_CURRENT_BINARY_DIR}/work/optimize)
set_tests_properties(cli_optimize_strip_family PROPERTIES TIMEOUT 600 LABELS integration)
# A design naming the mold body (geometry.mold, a STEP file) instead of its cavity.
add_test(NAME cli_mold_body
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_mold_body.py
                 $<TARGET_FILE:condor> ${PROJECT_SOURCE_DIR}/tests/geometry/data/post_mold.step
                 ${samples}/well-96/cavity.stl 400 ${CMAKE_CURRENT_BINARY_DIR}/work/mold-body)
set_tests_properties(cli_mold_body PROPERTIES TIMEOUT 600 LABELS integration)
# OpenCASCADE is opened by what reads STEP or IGES only (geometry/cad_reader.h).
add_test(NAME cli_lazy_cad_reader
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_lazy_cad_reader.py
                 $<TARGET_FILE:condor> ${PROJECT_SOURCE_DIR}/tests/geometry/data/post_mold.step
                 ${samples}/well-96/cavity.stl)
set_tests_properties(cli_lazy_cad_reader PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS integration)
# condor rank over every cavity of one mold body (geometry.cavity_index = "all"): a plate of
# three wells written by the test.
add_test(NAME cli_rank_cavities
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_rank_cavities.py
                 $<TARGET_FILE:condor> 400 ${CMAKE_CURRENT_BINARY_DIR}/work/rank-cavities)
set_tests_properties(cli_rank_cavities PROPERTIES TIMEOUT 600 LABELS integration)
# Printed molds from public repositories (docs/geometry.md, "Third-party molds"), kept outside
# this repository: CONDOR_THIRD_PARTY_MOLDS holds <name>/<file> with its LICENSE (skipped, exit 77,
# without them).
set(CONDOR_THIRD_PARTY_MOLDS "${PROJECT_SOURCE_DIR}/../shared/third_party_molds"
    CACHE PATH "Folder of the third-party mold files the integration tests run")
add_test(NAME cli_third_party_molds
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_third_party_molds.py
                 $<TARGET_FILE:condor> ${CONDOR_THIRD_PARTY_MOLDS} 600
                 ${CMAKE_CURRENT_BINARY_DIR}/work/third-party-molds)
set_tests_properties(cli_third_party_molds PROPERTIES TIMEOUT 600 LABELS integration
                     SKIP_RETURN_CODE 77)
# report.html of a run and of a ranking in headless Chromium (skipped, exit 77, without one).
add_test(NAME cli_reports_in_browser
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_reports.py $<TARGET_FILE:condor>
                 ${samples} 400 ${CMAKE_CURRENT_BINARY_DIR}/work/reports)
set_tests_properties(cli_reports_in_browser PROPERTIES TIMEOUT 600 LABELS integration
                     SKIP_RETURN_CODE 77)
# The printable mold of every sample design (`condor mold`, `condor run` with [mold] write).
add_test(NAME cli_mold
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_mold.py $<TARGET_FILE:condor>
                 ${samples} ${CMAKE_CURRENT_BINARY_DIR}/work/mold)
set_tests_properties(cli_mold PROPERTIES TIMEOUT 600 LABELS integration)
# Interruption and resume, provenance, failed writes, the output-folder lock, bad options.
add_test(NAME cli_trust
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_trust.py $<TARGET_FILE:condor>
                 ${samples}/well-96/well-96.toml 300 ${CMAKE_CURRENT_BINARY_DIR}/work/trust)
set_tests_properties(cli_trust PROPERTIES TIMEOUT 600 LABELS integration)

add_test(NAME cli_input_errors
         COMMAND ${CONDOR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_input_errors.py
                 $<TARGET_FILE:condor> ${samples}/pillar/pillar.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work/input-errors)
set_tests_properties(cli_input_errors PROPERTIES TIMEOUT 300 LABELS integration)
