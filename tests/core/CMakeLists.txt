condor_add_test_suite(core_tests
  SOURCES
    analytic_region_test.cpp
    contraction_test.cpp
    deformation_test.cpp
    energy_test.cpp
    lattice_test.cpp
    nematic_order_test.cpp
    # relaxer_test.cpp  <- anneal: add it back here when you write it (lead removed it so that
    #                      configure works for everyone until then)
    rng_test.cpp
    tension_test.cpp
    working_area_mask_test.cpp
  LIBS condor::core)
