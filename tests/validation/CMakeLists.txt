# Regression tests of the paper's validation claims (docs/validation.md) at reduced size: the real
# `condor` binary on the sample designs at a coarse lattice spacing, outputs read by meshio
# (tests/validation/validation_metrics.py, the same measures scripts/validate.py quotes at full
# size). tests/cli/CMakeLists.txt has already required python3 with meshio and numpy.
find_program(CONDOR_VALIDATION_PYTHON3 NAMES python3 HINTS /usr/bin NO_CACHE)
set(samples ${PROJECT_SOURCE_DIR}/share/designs)
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_validation.py)

# Free-floating 96-well gel, 637 cells at l0 = 400 µm: contraction rises with Delta (Sec. III A).
add_test(NAME validation_well_contraction_rises_with_delta
         COMMAND ${CONDOR_VALIDATION_PYTHON3} ${check} well $<TARGET_FILE:condor>
                 ${samples}/well-96/well-96.toml 400 ${CMAKE_CURRENT_BINARY_DIR}/work/well 0.15,0.5,0.9)
# Pillar mold, 2,499 cells at l0 = 300 µm, Delta 0.8: bow tie, long-axis alignment in the centre,
# short-axis alignment and the highest tension between the pillars (Sec. III C).
add_test(NAME validation_pillar_bow_tie_alignment_tension
         COMMAND ${CONDOR_VALIDATION_PYTHON3} ${check} pillar $<TARGET_FILE:condor>
                 ${samples}/pillar/pillar.toml 300 ${CMAKE_CURRENT_BINARY_DIR}/work/pillar 1)
set_tests_properties(validation_well_contraction_rises_with_delta
                     validation_pillar_bow_tie_alignment_tension
                     PROPERTIES TIMEOUT 900 LABELS "integration;validation")
