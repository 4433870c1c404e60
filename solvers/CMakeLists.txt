# hfdib_solvers: the physics (fluid now; IB coupling, DEM, colloids later) and the run driver.
add_library(hfdib_solvers
  fluid/PoissonMultigrid.cc
  fluid/MacGrid.cc
  fluid/FluidSolver.cc
  fluid/FluidParameters.cc
  amr/CompositeGrid.cc
  amr/CompositeMultigrid.cc
  amr/CompositeFluid.cc
  amr/CompositeFluidForcing.cc
  amr/CompositeFluidRegrid.cc
  amr/FixedSphereCase.cc
  amr/MovingSphere.cc
  amr/SettlingSphereCase.cc
  amr/AdaptiveRun.cc
  amr/AdaptiveCheckpoint.cc
  amr/AdaptiveCoupledRun.cc
  amr/CompositeBodies.cc
  amr/Regrid.cc
  coupling/ImmersedBoundary.cc
  coupling/ImplicitUpdate.cc
  coupling/SharedFaces.cc
  coupling/StaticWalls.cc
  coupling/CoupledSystem.cc
  coupling/VirtualMass.cc
  RunLoop.cc
  RunOutput.cc
  BodySeries.cc
  CoupledRun.cc
  rheology/Rheometer.cc
  rheology/Seeding.cc
  Simulation.cc
)
target_include_directories(hfdib_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(hfdib_solvers PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(hfdib_solvers
  PUBLIC hfdib_engine hfdib_geometry hfdib_dem
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json ${CHOLMOD_LIBRARY})
add_subdirectory(dem)
