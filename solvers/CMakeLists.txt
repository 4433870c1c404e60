# The physics, one target per layer, each linking only the layers it may use
# (scripts/check_layers.py lists the include rules; the run layer is run/, hfdib_run):
#   hfdib_fluid     incompressible Navier-Stokes on the uniform MAC grid (knows no particles)
#   hfdib_dem       rigid bodies in contact, usable without the fluid (solvers/dem/)
#   hfdib_coupling  the HFDIB immersed boundary between the fluid and the DEM bodies
#   hfdib_amr       the adaptive (composite) grid, its fluid and its bodies
#   hfdib_rheology  the rheometer's set-up and stress measures
#   hfdib_washcoat  the washcoat slurry's sizes and accounting (solvers/washcoat/)
add_subdirectory(dem)

add_library(hfdib_fluid
  fluid/PoissonMultigrid.cc
  fluid/MacGrid.cc
  fluid/FluidSolver.cc
  fluid/FluidParameters.cc
)
target_include_directories(hfdib_fluid PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(hfdib_fluid PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(hfdib_fluid PUBLIC hfdib_engine PRIVATE Eigen3::Eigen ${CHOLMOD_LIBRARY})

add_library(hfdib_coupling
  coupling/ImmersedBoundary.cc
  coupling/ImplicitUpdate.cc
  coupling/SharedFaces.cc
  coupling/StaticWalls.cc
  coupling/CoupledSystem.cc
  coupling/VirtualMass.cc
  coupling/CouplingCheckpoint.cc
)
target_link_libraries(hfdib_coupling PUBLIC hfdib_fluid hfdib_dem hfdib_geometry Eigen3::Eigen)

add_library(hfdib_amr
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
)
target_include_directories(hfdib_amr PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(hfdib_amr PUBLIC hfdib_coupling PRIVATE Eigen3::Eigen ${CHOLMOD_LIBRARY})

add_library(hfdib_rheology
  rheology/Rheometer.cc
  rheology/Seeding.cc
)
target_link_libraries(hfdib_rheology PUBLIC hfdib_coupling hfdib_dem
  PRIVATE nlohmann_json::nlohmann_json)

add_library(hfdib_washcoat
  washcoat/Slurry.cc
)
target_include_directories(hfdib_washcoat PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfdib_washcoat PUBLIC hfdib_engine PRIVATE fmt::fmt)

# Every solver layer, for the tests and benchmarks that use several.
add_library(hfdib_solvers INTERFACE)
target_link_libraries(hfdib_solvers INTERFACE hfdib_fluid hfdib_dem hfdib_coupling hfdib_amr
  hfdib_rheology hfdib_washcoat)
