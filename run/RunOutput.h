#pragma once
// The run-folder outputs shared by the fluid and the coupled runs of `hfdib run`
// (run/FluidRun.cc, run/CoupledRun.cc): the folder itself (resolved case, version,
// log), series.csv and the field snapshots.
#include <string>
#include <vector>

#include "engine/Output.h"
#include "engine/Parameters.h"
#include "engine/RunControl.h"
#include "run/Simulation.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib::detail {

/// Creates the output folder, writes case.resolved.toml and version.txt, attaches run.log.
void prepareRunFolder(const ParameterSet& params, const RunOptions& options);

/// The velocity scale U of the divergence and steadiness measures: the largest boundary, initial
/// or current speed (1 m/s when all are 0).
double referenceSpeed(const FluidCase& c, const Vec3d& maxVel);

/// fields_NNNNN.vdb / .xmf: pressure (Pa), speed, velocity (staggered in the VDB, cell-centred
/// in XDMF), the speed as a `density` fog, and any extra cell fields. Atomic.
class SnapshotWriter {
 public:
  SnapshotWriter(const std::string& dir, const OutputControl& oc) : dir_(dir), oc_(oc) {}
  /// Writes snapshot `index`; returns its base path (without extension).
  std::string write(const FluidSolver& s, int index,
                    const std::vector<ScalarFieldRef>& extra = {}) const;

 private:
  std::string dir_;
  OutputControl oc_;
};

/// series.csv: the step diagnostics plus the mean wall shear stress of every wall face, then
/// the caller's extra columns.
class SeriesWriter {
 public:
  SeriesWriter(const std::string& path, const FluidCase& fc, bool append,
               const std::vector<std::string>& extraColumns = {});
  void append(const FluidSolver& s, double dt, double cfl, double U,
              const std::vector<double>& extra = {});

 private:
  CsvSeries csv_;
  std::vector<int> wallFaces_;
};

}  // namespace hfdib::detail
