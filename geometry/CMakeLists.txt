# hfdib_geometry: level-set shapes, meshes, mass properties, surface sampling, overlaps (issue 3).
# OpenVDB stays PRIVATE (headers of the library are free of it except VdbAccess.h); CGAL lives in
# the static target hfdib_geometry_cgal (MeshImport.cc only, ~1-2 min and ~2 GB to compile), linked
# PRIVATE so that its -frounding-math does not reach other targets.
find_package(CGAL REQUIRED)
find_package(TIFF REQUIRED)
find_package(ZLIB REQUIRED)
add_library(hfdib_geometry_cgal STATIC MeshImport.cc)
target_include_directories(hfdib_geometry_cgal PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hfdib_geometry_cgal PRIVATE CGAL::CGAL Eigen3::Eigen fmt::fmt)

add_library(hfdib_geometry
  LevelSet.cc
  ShapeDistance.cc
  Shapes.cc
  MassProperties.cc
  SurfaceSampling.cc
  Overlap.cc
  TriangleMesh.cc
  BodyFrame.cc
  CtImport.cc
  RawVolume.cc
  PoreSize.cc
  SyntheticWall.cc
  SceneWriter.cc
  DenseDistance.cc
)
target_include_directories(hfdib_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfdib_geometry
  PUBLIC hfdib_engine Eigen3::Eigen
  PRIVATE hfdib_geometry_cgal OpenVDB::openvdb TBB::tbb TIFF::TIFF ZLIB::ZLIB fmt::fmt)
