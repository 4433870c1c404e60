#pragma once
// The pieces of `hfdib run` on the adaptive grid shared by the fluid run (AdaptiveRun.cc) and the
// coupled run (AdaptiveCoupledRun.cc).
#include <array>
#include <string>
#include <vector>

#include "engine/AmrHierarchy.h"
#include "engine/Output.h"
#include "engine/Parameters.h"
#include "engine/RunControl.h"
#include "run/Simulation.h"
#include "solvers/amr/CompositeFluid.h"
#include "solvers/fluid/FluidCase.h"

namespace hfdib::adaptive {

/// The static refinement of the refinement.* keys (walls, box). InputError when nothing at all
/// is refined (bodiesRefined: the coupled run refines around its bodies besides).
AmrHierarchy::Criterion criterionFromParameters(const ParameterSet& params, const FluidCase& fc,
                                                bool bodiesRefined);
std::array<BoundaryType, 6> types(const FluidCase& fc);
CompositeFluidSettings settingsFromCase(const FluidCase& fc);
/// initial = "taylor_green" (else at rest), projected.
void setInitialField(CompositeFluid& fluid, const FluidCase& fc);
/// max |u_a| per component over the leaves.
Vec3d maxSpeeds(const CompositeFluid& fluid);
/// The uniform solver's rule on the finest cells: time.cfl on the sum of the largest speeds
/// (the boundary speeds included), time.diffusion_max, time.dt_max, or time.dt_fixed.
double timeStep(const TimeControl& tc, const FluidCase& fc, const Vec3d& m, double timeLeft);
double kineticEnergy(const CompositeFluid& fluid, double density);
/// fields_NNNNN.vdb: pressure (Pa), velocity and the extra leaf fields; returns its path.
std::string writeFields(const CompositeFluid& fluid, const FluidCase& fc, const std::string& dir,
                        int& snapshot, const std::vector<ScalarFieldRef>& extra = {});
void logGrid(const AmrHierarchy& h, const CompositeGrid& grid, const FluidCase& fc);
/// InputError for what the adaptive runs do not support: --restart of a coupled run, a non-box
/// region, nothing to run, cell counts not multiples of 2^(levels - 1).
void checkCase(const ParameterSet& params, const RunOptions& options, const FluidCase& fc,
               const TimeControl& tc);

}  // namespace hfdib::adaptive
