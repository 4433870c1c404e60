# hfdib_run: the run layer of `hfdib run`: the one time loop (TimeLoop.cc) and a Stepper per run
# kind (fluid, adaptive fluid, coupled, adaptive coupled, DEM; the rheometer as hooks on the
# coupled kind), the dispatch from case.solver and refinement.levels, the run folder's outputs.
# The solvers below it never include it.
add_library(hfdib_run
  Simulation.cc
  TimeLoop.cc
  StepRule.cc
  RunOutput.cc
  BodySeries.cc
  FluidRun.cc
  DemRun.cc
  CoupledRun.cc
  RheometerRun.cc
  WashcoatRun.cc
  WashcoatScene.cc
  AdaptiveRun.cc
  AdaptiveCoupledRun.cc
)
target_include_directories(hfdib_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hfdib_run
  PUBLIC hfdib_solvers hfdib_dem hfdib_engine
  PRIVATE nlohmann_json::nlohmann_json)
