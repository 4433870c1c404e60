# hfdib_solvers: the physics: the fluid, the adaptive grid, the coupling, the rheometer's set-up.
# The runs that drive them are in run/ (hfdib_run).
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
  amr/AdaptiveCheckpoint.cc
  amr/CompositeBodies.cc
  amr/CompositeBodiesCheckpoint.cc
  amr/Regrid.cc
  coupling/ImmersedBoundary.cc
  coupling/ImplicitUpdate.cc
  coupling/SharedFaces.cc
  coupling/StaticWalls.cc
  coupling/CoupledSystem.cc
  coupling/VirtualMass.cc
  coupling/CouplingCheckpoint.cc
  rheology/Rheometer.cc
  rheology/Seeding.cc
)
target_include_directories(hfdib_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(hfdib_solvers PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(hfdib_solvers
  PUBLIC hfdib_engine hfdib_geometry hfdib_dem
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json ${CHOLMOD_LIBRARY})
add_subdirectory(dem)
