# condor::designs_format: the design file (TOML) parsed and checked into a Design, the region it
# describes (meshes or analytic shapes), seeding density <-> Delta.
add_library(condor_designs_format
  cell_density.cpp
  design.cpp
  design_mold.cpp
  design_region.cpp
  mold_keys.cpp
  mold_options.cpp
  toml_values.cpp
)
add_library(condor::designs_format ALIAS condor_designs_format)
target_include_directories(condor_designs_format PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(condor_designs_format
  PUBLIC condor::core condor::geometry
  PRIVATE tomlplusplus::tomlplusplus condor::warnings condor::opt)
