#include "engine/RunControl.h"

#include "engine/Errors.h"
#include "engine/Log.h"

namespace hfdib {

void declareRunParameters(ParameterSet& p) {
  p.declareReal("time.end", 20.0, 0.0, 1e12, "s", "Simulated time at which the run stops.");
  p.declareReal("time.cfl", 0.5, 1e-6, 1.0, "-",
                "Advective CFL limit dt (|u|+|v|+|w|)max / h of the adaptive time step.");
  p.declareReal("time.diffusion_max", 1e3, 1e-6, 1e12, "-",
                "Limit of the viscous number nu dt / h^2 (viscosity is implicit, so this only "
                "bounds the time error of slow viscous transients).");
  p.declareReal("time.dt_max", 1e30, 1e-15, 1e30, "s", "Largest time step.");
  p.declareReal("time.dt_fixed", 0.0, 0.0, 1e30, "s",
                "Fixed time step (0: adaptive from time.cfl and time.diffusion_max).");
  p.declareInt("time.max_steps", 0, 0, 1000000000, "-", "Step limit (0: none).");
  p.declareReal("time.steady_tolerance", 0.0, 0.0, 1.0, "-",
                "Stop when the flow is steady: max |u(n+1)-u(n)| / (dt U^2 / h) below this (0: "
                "off; U is the largest boundary or initial speed).");
  p.declareInt("output.progress_every", 50, 1, 1000000000, "-",
               "Steps between progress lines on the console and in run.log.");
  p.declareInt("output.series_every", 1, 1, 1000000000, "-",
               "Steps between rows of series.csv (coupled runs: and of bodies.csv).");
  p.declareReal("output.fields_interval", 0.0, 0.0, 1e30, "s",
                "Simulated time between field snapshots (0: only the final state).");
  p.declareBool("output.vdb", true, "Write OpenVDB snapshots (fields_NNNNN.vdb).");
  p.declareBool("output.xdmf", true, "Write XDMF/HDF5 snapshots for ParaView (fields_NNNNN.xmf).");
  p.declareReal("output.checkpoint_interval", 600.0, 0.0, 1e9, "s (wall clock)",
                "Wall-clock time between checkpoints (OUTDIR/checkpoint.bin, also written at the "
                "end); restart with 'hfdib run CASE --restart OUTDIR/checkpoint.bin'. 0: off.");
}

TimeControl timeControlFromParameters(const ParameterSet& p) {
  TimeControl t;
  t.endTime = p.getReal("time.end");
  t.cfl = p.getReal("time.cfl");
  t.diffusionMax = p.getReal("time.diffusion_max");
  t.dtMax = p.getReal("time.dt_max");
  t.dtFixed = p.getReal("time.dt_fixed");
  t.maxSteps = p.getInt("time.max_steps");
  t.steadyTolerance = p.getReal("time.steady_tolerance");
  return t;
}

OutputControl outputControlFromParameters(const ParameterSet& p) {
  OutputControl o;
  o.progressEvery = p.getInt("output.progress_every");
  o.seriesEvery = p.getInt("output.series_every");
  o.fieldsInterval = p.getReal("output.fields_interval");
  o.vdb = p.getBool("output.vdb");
  o.xdmf = p.getBool("output.xdmf");
  o.checkpointSeconds = p.getReal("output.checkpoint_interval");
  return o;
}

ProgressReporter::ProgressReporter(double endTime)
    : endTime_(endTime), start_(std::chrono::steady_clock::now()) {}

double ProgressReporter::wallSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressReporter::report(long step, double time, double dt, double cfl, double divergence,
                              int pressureIterations) {
  const double wall = wallSeconds();
  const double eta = time > 0 ? wall * (endTime_ - time) / time : 0;
  logger().info("step {:7d}  t {:.5e}  dt {:.3e}  CFL {:.3f}  div {:.2e}  p-iter {:2d}  wall {:.1f}s"
                "  ETA {:.1f}s",
                step, time, dt, cfl, divergence, pressureIterations, wall, std::max(0.0, eta));
}

}  // namespace hfdib
