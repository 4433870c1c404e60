#pragma once
// `hfdib run` with case.solver = "coupled": the fluid of the domain, fluid, boundary, pressure,
// momentum and initial keys and the DEM bodies of the [material|shape|wall|body|pour.NAME] tables
// and dem.* keys, advanced together by coupling::CoupledSystem (the HFDIB immersed boundary,
// docs/METHOD.md "Immersed bodies"). Shapes get their level sets at the coupling resolution
// (coupling::couplingResolution: voxel h/2, band 2 h); the time step is the fluid's (time.*),
// or automatic with the coupling.* limits. Outputs: series.csv, bodies.csv, body_names.csv and
// fields_NNNNN.vdb/.xmf with the solid fraction `solid`.
#include <functional>
#include <string>

#include "engine/Checkpoint.h"
#include "engine/Parameters.h"
#include "run/Simulation.h"
#include "solvers/dem/DemCase.h"
#include "solvers/dem/Lubrication.h"
#include "solvers/fluid/FluidCase.h"

namespace hfdib {

class FluidSolver;
namespace coupling {
class CoupledSystem;
}
namespace dem {
class DemCase;
class DemSystem;
}

/// What a driver built on the coupled run (the rheometer, solvers/rheology/) adds to it; every
/// hook is optional.
struct CoupledRunHooks {
  /// Right after the DemCase is built from the tables, before the bodies are checked against
  /// the fluid box: bodies the driver places itself (dem::DemCase::addBodies).
  std::function<void(dem::DemCase&)> placeBodies;
  /// After the case is built and checked, before the first output: initial fields and body
  /// velocities.
  std::function<void(FluidSolver&, dem::DemSystem&)> start;
  /// After every fluid step (dt: the step just taken).
  std::function<void(const FluidSolver&, const coupling::CoupledSystem&, double dt)> step;
  /// After every fluid step, after `step`: a driver that adds, removes or stops bodies (an open
  /// scene's inlet and outlet); it renumbers the coupling (CoupledSystem::renumberBodies).
  std::function<void(FluidSolver&, dem::DemCase&, coupling::CoupledSystem&)> changeBodies;
  /// Whether bodies.csv is written (one row per body and output step); a driver whose bodies
  /// come and go writes its own record instead.
  bool bodySeries = true;
  /// After the last step, with the output folder (summary outputs, written atomically).
  std::function<void(const std::string& outputDir)> finish;
  /// The driver's own state in checkpoints (its records so far), and the checkpoint kind that
  /// names the driver ("rheology"; empty: "coupled").
  std::function<void(CheckpointWriter&)> save;
  std::function<void(const CheckpointReader&)> restore;
  std::string kind;
};

/// Declares the coupling.* keys.
void declareCoupledParameters(ParameterSet& params);

/// The coupling.* keys, read once (couplingParameters); the runs see this, not the keys.
struct CouplingParameters {
  double maxBodyCells = 0.5;        ///< coupling.max_body_cells, fluid cells per step
  double relaxationFraction = 0.25; ///< coupling.relaxation_fraction
  double diffusionMax = 4;          ///< coupling.diffusion_max, nu dt / h^2
  double virtualMass = 8;           ///< coupling.virtual_mass, C
  bool implicitUpdate = false;      ///< coupling.body_update = "implicit"
  bool staticCellsInactive = true;  ///< coupling.static_cells_inactive
  double gapFreeCells = 0.25, gapFullCells = 0.75;  ///< coupling.gap_*_cells
  bool lubrication = false;         ///< coupling.lubrication
  /// coupling.lubrication_*: cut-offs in fluid cells, the minimum gap as a fraction of R*.
  double lubricationCutoffCells = 0.75, lubricationMinGap = 0.005;
  bool lubricationTangential = false;
  double tangentialCutoffCells = 0.5, tangentialCutoffPairCells = 1.0;

  /// The sub-grid lubrication for a fluid of dynamic viscosity `dynamicViscosity` (Pa s) on
  /// cells of `voxelSize` (the cut-offs in cells become metres), whether or not `lubrication`
  /// is on: what a coupled run applies when it is.
  dem::LubricationOptions lubricationFor(double dynamicViscosity, double voxelSize) const;
};
CouplingParameters couplingParameters(const ParameterSet& params);

/// couplingParameters(params).lubricationFor(dynamicViscosity, voxelSize).
dem::LubricationOptions lubricationOptions(const ParameterSet& params, double dynamicViscosity,
                                           double voxelSize);

namespace detail {
/// Shared with the adaptive-grid coupled run (solvers/amr/AdaptiveCoupledRun.cc).

/// The DEM shapes' level sets for fluid cells of h: voxel h/2, a narrow band of
/// max(2 h, bandCells h) (the coupling needs the cell half-diagonal; the adaptive grid's
/// refinement reads the distance further out), at least 2 fluid cells across (InputError).
dem::ShapeResolution couplingShapes(double h, double bandCells = 2);
/// InputError when fluid.body_force has a component along dem.gravity (gravity acts on the
/// bodies only: their weight and the buoyancy).
void checkNoFluidGravity(const ParameterSet& p, const FluidCase& fc);
/// InputError when a shape's band is narrower than the cell half-diagonal, a body's centre
/// lies outside the fluid box, or a body reaches through a non-periodic box face
/// (checkBodiesInsideFaces).
void checkCoupledGeometry(const ParameterSet& p, const FluidCase& fc, const dem::DemCase& dc);
/// InputError naming the body, the face and the depth when a body's surface (its surface points;
/// an exact sphere's radius) reaches more than kFaceOverlapCells through a wall, inlet or outlet
/// face of the fluid box.
void checkBodiesInsideFaces(const FluidCase& fc, const dem::DemCase& dc);
/// How far (fluid cells) a body may press into a box face: a contact's overlap.
inline constexpr double kFaceOverlapCells = 0.1;
/// The coupling's messages name bodies by index ("body 3"); this names them by their table
/// ("body.ball", "pour.grains[3]"), with where the body was given in front and the keys of the
/// densities at the end if withWhere.
std::string nameBodies(const std::string& message, const dem::DemCase& dc, bool withWhere);
/// The longest step t over which a body at speed v under acceleration a travels at most
/// `reach`: v t + a t^2 / 2 = reach (1e300 when v = a = 0).
double travelLimitedStep(double v, double a, double reach);
/// coupling.diffusion_max: its default and the largest viscous number nu dt / h^2 a coupled
/// step may take (the forcing's convergence over steps; docs/VALIDATION.md).
inline constexpr double kCouplingDiffusionDefault = 4.0, kCouplingDiffusionMax = 16.0;
/// The step at viscous number diffusionMax (1e300 without viscosity).
double diffusionLimitedStep(const FluidCase& fc, double diffusionMax);
/// InputError when a fixed step's nu dt / h^2 exceeds kCouplingDiffusionMax.
void checkFixedStepDiffusion(const ParameterSet& p, const FluidCase& fc, double dt);
/// The largest buoyancy-reduced gravity |1 - rho_f / rho_p| |g| of a free body, m/s^2.
double reducedGravity(const dem::DemSystem& dem, double rhoF);
/// SimulationError (naming the step, time, body and last snapshot) when a free body's state is
/// not finite or its centre left the fluid box along a walled axis.
void checkBodyStates(const dem::DemCase& dc, const FluidCase& fc, long step, double t,
                     const std::string& lastGood);
}  // namespace detail

/// Runs a coupled case. Throws InputError (bad case: also a body lighter than the fluid, a fixed
/// step above the coupling's stability limit, a body outside the fluid box), SimulationError
/// (NaN, solver failure, a body leaving the fluid box), IoError.
RunSummary runCoupledCase(const ParameterSet& params, const RunOptions& options,
                          const CoupledRunHooks& hooks = {});

}  // namespace hfdib
