condor_add_test_suite(core_tests
  SOURCES
    analytic_region_test.cpp
    anneal_schedule_test.cpp
    checkpoint_test.cpp
    coarse_model_test.cpp
    contraction_test.cpp
    deformation_test.cpp
    energy_test.cpp
    ground_state_test.cpp
    lattice_test.cpp
    nematic_order_test.cpp
    relaxer_test.cpp
    rng_test.cpp
    sweep_test.cpp
    tension_test.cpp
    working_area_mask_test.cpp
  LIBS condor::core)
