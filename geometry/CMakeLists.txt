# condor::geometry: meshes in (assimp, CGAL checks), voxel masks (OpenVDB, CGAL exact inside
# tests), predicted tissue out as a mesh. The only module that links the mesh libraries; keep
# CGAL- and OpenVDB-heavy code in few translation units (compile time).
add_library(condor_geometry
  units.cpp
)
add_library(condor::geometry ALIAS condor_geometry)
target_include_directories(condor_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(condor_geometry
  PUBLIC condor::core
  PRIVATE assimp::assimp CGAL::CGAL OpenVDB::openvdb condor::warnings condor::opt)
