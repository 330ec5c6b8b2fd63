# GoogleTest suite of condor::designs (tests/designs/*_test.cpp).
condor_add_test_suite(designs_tests
  SOURCES
    cells_vtu_test.cpp
    design_test.cpp
    raster_image_test.cpp
    run_design_test.cpp
    run_summary_test.cpp
    scores_test.cpp
    top_view_test.cpp
  LIBS condor::designs PNG::PNG)

# Ranking and calibration (owner: rank).
condor_add_test_suite(ranking_tests
  SOURCES
    assay_data_test.cpp
    calibration_test.cpp
    ranking_test.cpp
  LIBS condor::designs)
