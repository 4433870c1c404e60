#include "run/RunOutput.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Version.h"

namespace hfdib::detail {
namespace fs = std::filesystem;

void prepareRunFolder(const ParameterSet& params, const RunOptions& options) {
  const std::string& dir = options.outputDir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(fmt::format("cannot create output folder '{}': {}", dir, ec.message()));
  writeFileAtomic(dir + "/case.resolved.toml",
                  fmt::format("# resolved case of {} (HFDIB-VDB {})\n{}", options.caseSource,
                              HFDIB_VERSION, params.toToml(false)));
  writeFileAtomic(dir + "/version.txt", std::string(HFDIB_VERSION) + "\n");
  attachLogFile(dir + "/run.log");
  logger().info("output folder {}", dir);
}

double referenceSpeed(const FluidCase& c, const Vec3d& m) {
  double u = c.initial == "rest" ? 0.0 : c.initialVelocity;
  for (const auto& f : c.faces)
    for (double v : f.velocity) u = std::max(u, std::abs(v));
  u = std::max({u, m[0], m[1], m[2]});
  return u > 0 ? u : 1.0;
}

std::string SnapshotWriter::write(const FluidSolver& s, int index,
                                  const std::vector<ScalarFieldRef>& extra) const {
  const std::string base = fmt::format("{}/fields_{:05d}", dir_, index);
  const BlockTopology& t = s.topology();
  std::vector<double> pressure(s.pressureKinematic());
  for (auto& v : pressure) v *= s.fluidCase().density;
  std::array<std::vector<double>, 3> cc;
  for (int a = 0; a < 3; ++a) cc[a] = s.cellCentredVelocity(a);
  std::vector<double> speed(t.cellCount()), fog(t.cellCount());
  double vmax = 0;
  for (size_t c = 0; c < speed.size(); ++c) {
    speed[c] = std::sqrt(cc[0][c] * cc[0][c] + cc[1][c] * cc[1][c] + cc[2][c] * cc[2][c]);
    vmax = std::max(vmax, speed[c]);
  }
  for (size_t c = 0; c < speed.size(); ++c) fog[c] = vmax > 0 ? speed[c] / vmax : 0;
  std::vector<ScalarFieldRef> scalars = {{"pressure", &pressure}, {"speed", &speed}};
  scalars.insert(scalars.end(), extra.begin(), extra.end());
  const auto& u = s.velocity();
  if (oc_.vdb) writeVdb(base + ".vdb", t, scalars, {{"velocity", {&u[0], &u[1], &u[2]}}}, &fog);
  if (oc_.xdmf) writeXdmf(base, t, s.time(), scalars, {{"velocity", {&cc[0], &cc[1], &cc[2]}}});
  return base;
}

SeriesWriter::SeriesWriter(const std::string& path, const FluidCase& fc, bool append,
                           const std::vector<std::string>& extraColumns) {
  std::vector<std::string> cols = {"step", "time", "dt", "cfl", "kinetic_energy",
                                   "max_divergence", "divergence_h_over_U",
                                   "pressure_iterations", "pressure_residual",
                                   "viscous_iterations"};
  for (int f = 0; f < 6; ++f) {
    if (fc.faces[f].type != BoundaryType::Wall) continue;
    wallFaces_.push_back(f);
    for (int a = 0; a < 3; ++a)
      if (a != f / 2) cols.push_back(fmt::format("tau_{}_{}", kFaceNames[f], "xyz"[a]));
  }
  cols.insert(cols.end(), extraColumns.begin(), extraColumns.end());
  csv_ = CsvSeries(path, cols, append);
}

void SeriesWriter::append(const FluidSolver& s, double dt, double cfl, double U,
                          const std::vector<double>& extra) {
  const StepStats& st = s.lastStep();
  const double h = s.topology().voxelSize();
  std::vector<double> row = {double(s.stepCount()), s.time(), dt, cfl, s.kineticEnergy(),
                             st.maxDivergence, st.maxDivergence * h / U,
                             double(st.pressureIterations), st.pressureResidual,
                             double(st.momentumIterations)};
  for (int f : wallFaces_) {
    // The traction the step's momentum balance carried into the wall. The end-of-step gradient
    // (wallShearStress) also counts the forcing's pull on faces next to the wall where a body
    // nearly touches it, which the wall never receives (docs/RHEOLOGY.md, "Plates against
    // stresslets"); in a steady flow without bodies the two are the same.
    const Vec3d tau = s.stepWallShearStress(f);
    for (int a = 0; a < 3; ++a)
      if (a != f / 2) row.push_back(tau[a]);
  }
  row.insert(row.end(), extra.begin(), extra.end());
  csv_.append(row);
}

}  // namespace hfdib::detail
