# hfdib_dem: rigid bodies of any shape in contact (level-set DEM), usable without the fluid.
add_library(hfdib_dem
  RigidBody.cc
  ContactLaw.cc
  ContactShape.cc
  NarrowPhase.cc
  ContactLens.cc
  BroadPhase.cc
  DemSystem.cc
  DemForces.cc
  DemColloid.cc
  Colloid.cc
  ColloidPairs.cc
  ColloidModel.cc
  DemCase.cc
  DemCaseBuild.cc
  DemCasePour.cc
  DemCaseOutput.cc
  DemCheckpoint.cc
  DemCaseColloid.cc
)
target_include_directories(hfdib_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfdib_dem PUBLIC hfdib_geometry hfdib_engine Eigen3::Eigen TBB::tbb)
