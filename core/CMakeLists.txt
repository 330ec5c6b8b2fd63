# condor::core: the CONDOR model and its solvers. Eigen and TBB only: no files, no mesh libraries.
add_library(condor_core
  analytic_region.cpp
  anneal_presets.cpp
  anneal_schedule.cpp
  checkpoint.cpp
  coarse_model.cpp
  contraction.cpp
  deformation.cpp
  energy.cpp
  error.cpp
  ground_state.cpp
  lattice.cpp
  model.cpp
  nematic_order.cpp
  relaxer.cpp
  slot_table.cpp
  sweep.cpp
  tension.cpp
  working_area_mask.cpp
)
add_library(condor::core ALIAS condor_core)
target_include_directories(condor_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(condor_core
  PUBLIC Eigen3::Eigen TBB::tbb
  PRIVATE condor::warnings condor::opt)
target_compile_features(condor_core PUBLIC cxx_std_20)
# The sweep kernel's and the relaxer's sqrt never see a negative argument; without errno the
# compiler may vectorise them (results are unchanged: IEEE sqrt is exact-rounded either way).
set_source_files_properties(sweep.cpp relaxer.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
