# condor::designs: design files, sample molds, scores, rankings, calibration, output files.
add_library(condor_designs
  cell_density.cpp
)
add_library(condor::designs ALIAS condor_designs)
target_include_directories(condor_designs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(condor_designs
  PUBLIC condor::core condor::geometry
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PNG::PNG fmt::fmt
          condor::warnings condor::opt)
