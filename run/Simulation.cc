#include "run/Simulation.h"

#include <fmt/format.h>

#include <functional>
#include <map>
#include <utility>

#include "engine/Errors.h"
#include "engine/RunControl.h"
#include "run/AdaptiveCoupledRun.h"
#include "run/AdaptiveRun.h"
#include "run/CoupledRun.h"
#include "run/RheometerRun.h"
#include "run/TimeLoop.h"
#include "run/WashcoatRun.h"
#include "solvers/dem/DemCase.h"
#include "solvers/fluid/FluidCase.h"
#include "solvers/rheology/Rheometer.h"

namespace hfdib {

ParameterSet makeParameterSet() {
  ParameterSet p;
  p.declareChoice("case.solver", "fluid", {"fluid", "dem", "coupled", "rheology", "washcoat"},
                  "What runs: 'fluid' (Navier-Stokes on the grid), 'dem' (dry granular DEM: "
                  "bodies, walls and gravity only; no fluid grid is built and the domain, fluid, "
                  "boundary, pressure, momentum and initial keys are ignored) or 'coupled' (the "
                  "fluid and the DEM bodies through the HFDIB immersed boundary: both sets of "
                  "keys; docs/METHOD.md, 'Immersed bodies') or 'rheology' (the virtual Couette "
                  "rheometer: a coupled case whose plates, periodic sides and bodies come from "
                  "the rheometer.* keys; docs/RHEOLOGY.md) or 'washcoat' (slurry pushed "
                  "through a porous filter wall: a coupled case whose wall and particles come "
                  "from the washcoat.* keys; docs/WASHCOAT.md).");
  declareFluidParameters(p);
  declareRunParameters(p);
  dem::declareDemParameters(p);
  declareCoupledParameters(p);
  rheology::declareRheometerParameters(p);
  washcoat::declareWashcoatParameters(p);
  declareRefinementParameters(p);
  return p;
}

RunSummary runCase(const ParameterSet& params, const RunOptions& options) {
  // The one dispatch table: (case.solver, adaptive grid) -> run kind.
  // The second member is the kind its checkpoints carry (run::Stepper::kind), which a restart
  // must find in the checkpoint; empty: the kind cannot restart yet and refuses it itself
  // (washcoat: its particles are not in checkpoints).
  using Run = std::function<RunSummary(const ParameterSet&, const RunOptions&)>;
  static const std::map<std::pair<std::string, bool>, std::pair<Run, std::string>> kinds = {
      {{"fluid", false}, {runFluidCase, "fluid"}},
      {{"fluid", true}, {runAdaptiveCase, "adaptive_fluid"}},
      {{"coupled", false}, {[](const ParameterSet& p, const RunOptions& o) {
                              return runCoupledCase(p, o);
                            },
                            "coupled"}},
      {{"coupled", true}, {runAdaptiveCoupledCase, "adaptive_coupled"}},
      {{"dem", false}, {runDemCase, "dem"}},
      {{"rheology", false}, {rheology::runRheometerCase, "rheology"}},
      {{"washcoat", false}, {washcoat::runWashcoatCase, ""}},
  };
  const std::string kind = params.getString("case.solver");
  const bool adaptive = adaptiveRequested(params);
  const auto it = kinds.find({kind, adaptive});
  if (it == kinds.end())
    throw InputError(fmt::format(
        "refinement.levels = {} with case.solver = \"{}\": the adaptive grid runs fluid and "
        "coupled cases (docs/ADAPTIVE.md)",
        params.getInt("refinement.levels"), kind));
  if (options.restartPath.empty() || options.dryRun || it->second.second.empty())
    return it->second.first(params, options);
  // The checkpoint is found and checked before anything is built or written.
  RunOptions resumed = options;
  resumed.restartPath = run::resolveRestart(options.restartPath, options.outputDir);
  CheckpointReader(resumed.restartPath).expectKind(it->second.second);
  return it->second.first(params, resumed);
}

}  // namespace hfdib
