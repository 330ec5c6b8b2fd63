# condor::designs: design files, sample molds, scores, rankings, calibration, output files.
add_library(condor_designs
  assay_data.cpp
  atomic_file.cpp
  bitmap_font.cpp
  calibration.cpp
  cell_density.cpp
  cells_vtu.cpp
  design.cpp
  design_region.cpp
  plot_svg.cpp
  ranking.cpp
  raster_image.cpp
  run_design.cpp
  run_summary.cpp
  scores.cpp
  top_view.cpp
)
add_library(condor::designs ALIAS condor_designs)
target_include_directories(condor_designs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(condor_designs
  PUBLIC condor::core condor::geometry
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PNG::PNG fmt::fmt
          condor::warnings condor::opt)

# `mpirun -np N condor rank` (issue 9): only with MPI; dependents see CONDOR_WITH_MPI=1.
if(CONDOR_MPI)
  target_sources(condor_designs PRIVATE mpi_rank.cpp)
  target_link_libraries(condor_designs PUBLIC MPI::MPI_CXX)
  target_compile_definitions(condor_designs PUBLIC CONDOR_WITH_MPI=1)
endif()
