# condor::geometry: meshes in (assimp, CGAL checks), voxel masks (OpenVDB, CGAL exact inside
# tests), predicted tissue out as a mesh. The only module that links the mesh libraries; keep
# CGAL- and OpenVDB-heavy code in few translation units (compile time): check_mesh, repair_mesh
# (CGAL), mold_region (OpenVDB + CGAL AABB tree), cavity_from_mold (OpenVDB), printable_mold
# (CGAL corefinement), tissue_mesh (OpenVDB), tissue_untangle (CGAL); OpenCASCADE only in
# cad_reader, its own library (below).
add_library(condor_geometry
  atomic_file.cpp
  cavity_from_mold.cpp
  check_mesh.cpp
  child_process.cpp
  extrude_outline.cpp
  load_cad.cpp
  load_mesh.cpp
  mold_constraints.cpp
  mold_layout.cpp
  mold_region.cpp
  outline_2d.cpp
  polygon_boolean_2.cpp
  printable_mold.cpp
  repair_mesh.cpp
  stored_mesh.cpp
  tissue_deformation.cpp
  tissue_mesh.cpp
  tissue_untangle.cpp
  triangle_mesh.cpp
  units.cpp
  write_mesh.cpp
)
add_library(condor::geometry ALIAS condor_geometry)
target_include_directories(condor_geometry PUBLIC ${PROJECT_SOURCE_DIR})
# CGAL_LINKED_WITH_TBB: CGAL's Parallel_tag algorithms (self-intersections) use TBB, which core
# already links.
target_compile_definitions(condor_geometry PRIVATE CGAL_LINKED_WITH_TBB)
target_link_libraries(condor_geometry
  PUBLIC condor::core
  PRIVATE assimp::assimp CGAL::CGAL OpenVDB::openvdb TBB::tbb condor::warnings condor::opt)

# The STEP/IGES reader (OpenCASCADE): in a shared build a library of its own that load_cad opens
# the first time a CAD file is read, so that the commands and runs that read none do not load and
# relocate OpenCASCADE's libraries at start-up (geometry/cad_reader.h). It is built beside
# libcondor_geometry.so and installed beside it (top CMakeLists.txt), where load_cad looks for it.
get_target_property(condor_geometry_type condor_geometry TYPE)
set(condor_occt_libs TKSTEP TKIGES TKXSBase TKMesh TKBRep TKTopAlgo TKG3d TKMath TKernel)
if(condor_geometry_type STREQUAL "SHARED_LIBRARY")
  add_library(condor_cad_reader MODULE cad_reader.cpp)
  target_include_directories(condor_cad_reader PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(condor_cad_reader
    PRIVATE condor::core ${condor_occt_libs} condor::warnings condor::opt)
  # OpenCASCADE's headers are not warning-clean under condor's flags: system includes.
  target_include_directories(condor_cad_reader SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  set_target_properties(condor_cad_reader PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} INSTALL_RPATH "$ORIGIN")
  target_compile_definitions(condor_geometry
    PRIVATE CONDOR_CAD_READER_FILE="$<TARGET_FILE_NAME:condor_cad_reader>")
  target_link_libraries(condor_geometry PRIVATE ${CMAKE_DL_LIBS})
  # Whatever links condor_geometry gets the reader built too.
  add_dependencies(condor_geometry condor_cad_reader)
else()
  target_sources(condor_geometry PRIVATE cad_reader.cpp)
  target_compile_definitions(condor_geometry PRIVATE CONDOR_CAD_READER_LINKED)
  target_link_libraries(condor_geometry PRIVATE ${condor_occt_libs})
  target_include_directories(condor_geometry SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
endif()

# CGAL's 2-D arrangements (the polygon booleans of mold families) reach a face through a filtered
# iterator by a static downcast that UBSan's vptr check reports inside CGAL's own headers; the
# ignorelist does not reach that check, so it is off for the one file that includes them. A source
# file's options come after the -fsanitize flags condor::opt gives the target; a target option would
# come before them and be overridden.
if(CONDOR_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set_source_files_properties(polygon_boolean_2.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
