#include "engine/RunControl.h"

#include <algorithm>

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
  p.declareReal("output.checkpoint_minutes", 10.0, 0.0, 1e9, "min (wall clock)",
                "Wall-clock time between checkpoints (OUTDIR/checkpoint_NNNNNNNN.h5, NNNNNNNN the "
                "step; the last two are kept, and one is written at the end and when the run is "
                "stopped by SIGINT or SIGTERM); continue with 'hfdib run CASE -o OUTDIR "
                "--restart'. 0 and output.checkpoint_every = 0: no checkpoints.");
  p.declareInt("output.checkpoint_every", 0, 0, 1000000000, "steps",
               "Steps between checkpoints, besides output.checkpoint_minutes (0: by wall time "
               "only).");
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
  o.checkpointSeconds = 60 * p.getReal("output.checkpoint_minutes");
  o.checkpointEvery = p.getInt("output.checkpoint_every");
  return o;
}

ProgressReporter::ProgressReporter(double endTime, long maxSteps, long startStep, double startTime)
    : endTime_(endTime),
      maxSteps_(maxSteps),
      startStep_(startStep),
      startTime_(startTime),
      start_(std::chrono::steady_clock::now()) {}

double ProgressReporter::eta(long step, double time) const {
  // The fraction of the run still to go, by time.end or by time.max_steps, whichever comes
  // first, measured from where this process started (a restart included).
  double done = time - startTime_, left = endTime_ - time;
  double fraction = done > 0 ? left / done : 0;
  if (maxSteps_ > 0 && step > startStep_) {
    const double byStep = double(maxSteps_ - step) / double(step - startStep_);
    fraction = done > 0 ? std::min(fraction, byStep) : byStep;
  }
  return std::max(0.0, wallSeconds() * fraction);
}

double ProgressReporter::wallSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressReporter::report(long step, double time, double dt, double cfl, double divergence,
                              int pressureIterations, const std::string& extra) {
  logger().info("step {:7d}  t {:.5e}  dt {:.3e}  CFL {:.3f}  div {:.2e}  p-iter {:2d}{}{}  wall "
                "{:.1f}s  ETA {:.1f}s",
                step, time, dt, cfl, divergence, pressureIterations, extra.empty() ? "" : "  ",
                extra, wallSeconds(), eta(step, time));
}

}  // namespace hfdib
