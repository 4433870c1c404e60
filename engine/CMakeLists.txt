# hfdib_engine: case parameters, block topology over OpenVDB, I/O, logging. Knows no physics.
# Boost.Math (Student t quantile in SteadyStatistics.cc), header-only (Debian libboost-dev).
find_package(Boost CONFIG REQUIRED COMPONENTS headers)
find_package(PNG REQUIRED)  # Debian libpng-dev: PngImage.cc
add_library(hfdib_engine
  Parameters.cc
  Topology.cc
  AmrHierarchy.cc
  AmrOutput.cc
  Log.cc
  RunControl.cc
  Checkpoint.cc
  SteadyStatistics.cc
  Output.cc
  VdbOutput.cc
  XdmfOutput.cc
  PngImage.cc
)
target_include_directories(hfdib_engine PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(hfdib_engine
  PUBLIC TBB::tbb fmt::fmt spdlog::spdlog
  PRIVATE OpenVDB::openvdb tomlplusplus::tomlplusplus hdf5::hdf5 Boost::headers PNG::PNG)
configure_file(Version.h.in ${PROJECT_BINARY_DIR}/engine/Version.h @ONLY)
