#include "solvers/fluid/FluidSolver.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/ParallelOps.h"

namespace hfdib {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double faceDot(const FaceField& x, const FaceField& y) {
  double s = 0;
  for (int a = 0; a < 3; ++a) s += dot(x[a], y[a]);
  return s;
}

}  // namespace

std::shared_ptr<BlockTopology> FluidSolver::buildTopology(const FluidCase& c) {
  std::array<bool, 3> periodic{c.periodic(0), c.periodic(1), c.periodic(2)};
  std::function<bool(int, int, int)> fluid = [](int, int, int) { return true; };
  if (c.region == "sphere") {
    const double cx = 0.5 * c.cells[0], cy = 0.5 * c.cells[1], cz = 0.5 * c.cells[2];
    const double r = 0.5 * std::min({c.cells[0], c.cells[1], c.cells[2]});
    fluid = [=](int i, int j, int k) {
      const double dx = i + 0.5 - cx, dy = j + 0.5 - cy, dz = k + 0.5 - cz;
      return dx * dx + dy * dy + dz * dz < r * r;
    };
  }
  if (c.solid) fluid = [region = fluid, solid = c.solid](int i, int j, int k) {
    return region(i, j, k) && !solid(i, j, k);
  };
  auto topo = BlockTopology::build(c.cells, periodic, c.voxelSize, fluid);
  const size_t dropped = topo->dropIsolatedPockets(c.openFaces());
  if (dropped > 0)
    logger().warn("removed {} fluid cells in pockets not connected to the main flow region",
                  dropped);
  if (topo->fluidCount() == 0) throw InputError("domain: the case has no fluid cells");
  return topo;
}

FluidSolver::FluidSolver(const FluidCase& c)
    : case_(c), topo_(buildTopology(c)), mac_(topo_, c.faces, c.advection == "van_leer") {
  poisson_ = std::make_unique<PoissonMultigrid>(topo_, c.openFaces());
  u_ = mac_.makeFaceField();
  advPrev_ = adv_ = work_ = rhs_ = delta_ = cgDirection_ = cgProduct_ = u_;
  p_.assign(topo_->cellCount(), 0.0);
  phi_ = div_ = poissonRhs_ = p_;
  mac_.applyFixedValues(u_);
  if (c.initial == "taylor_green") {
    const double kx = 2 * M_PI / (c.cells[0] * c.voxelSize);
    const double ky = 2 * M_PI / (c.cells[1] * c.voxelSize);
    const double U = c.initialVelocity;
    setVelocity([=](int a, double x, double y, double) {
      if (a == 0) return U * std::sin(kx * x) * std::cos(ky * y);
      if (a == 1) return -U * std::cos(kx * x) * std::sin(ky * y);
      return 0.0;
    });
  }
}

void FluidSolver::setVelocity(const std::function<double(int, double, double, double)>& velocity) {
  const double h = topo_->voxelSize();
  for (int a = 0; a < 3; ++a)
    forEachIndex(topo_->cellCount(), [&](size_t c) {
      if (mac_.kind(a)[c] != kUnknown) return;
      const Coord3 g = topo_->cellCoord(int64_t(c));
      double pos[3] = {(g[0] + 0.5) * h, (g[1] + 0.5) * h, (g[2] + 0.5) * h};
      pos[a] -= 0.5 * h;
      u_[a][c] = velocity(a, pos[0], pos[1], pos[2]);
    });
  mac_.extrapolateOutlets(u_);
  solveInitialPressure();
}

void FluidSolver::solveInitialPressure() {
  // Consistent initial pressure: Laplacian(p) = div(-div(u u) + g), Neumann at walls.
  mac_.advection(u_, adv_);
  for (int a = 0; a < 3; ++a)
    forEachIndex(topo_->cellCount(), [&](size_t c) {
      const uint8_t k = mac_.kind(a)[c];
      work_[a][c] = (k == kUnknown) ? -adv_[a][c] + case_.bodyForce[a] : 0.0;
    });
  mac_.divergence(work_, div_);
  const double h = topo_->voxelSize();
  forEachIndex(p_.size(), [&](size_t c) { poissonRhs_[c] = -h * h * div_[c]; });
  std::fill(p_.begin(), p_.end(), 0.0);
  poisson_->solve(poissonRhs_, p_, case_.pressureTolerance, case_.pressureMaxIterations);
}

int FluidSolver::solveViscous(double a, const FaceField& rhs, FaceField& x) {
  // (I - a/h^2 * L_hom) x = rhs on unknown faces; Jacobi-preconditioned CG over all three
  // components at once. Vector updates are fused with the reductions they feed.
  const double h = topo_->voxelSize();
  const double k = a / (h * h);
  FaceField& r = rhs_;  // overwritten: rhs is consumed
  FaceField& pdir = cgDirection_;
  FaceField& q = cgProduct_;
  // x holds the initial guess on entry; r = rhs - A x (r aliases rhs).
  const double bNorm = std::sqrt(faceDot(rhs, rhs));
  if (bNorm == 0) {
    for (int c = 0; c < 3; ++c) std::fill(x[c].begin(), x[c].end(), 0.0);
    return 0;
  }
  mac_.helmholtz(x, k, q);
  double r0 = 0;
  for (int c = 0; c < 3; ++c) {
    auto& rc = r[c];
    const auto& qc = q[c];
    const auto& bc = rhs[c];
    r0 += deterministicSum(rc.size(), [&](size_t i) {
      rc[i] = bc[i] - qc[i];
      return rc[i] * rc[i];
    });
  }
  if (std::sqrt(r0) <= case_.momentumTolerance * bNorm) return 0;
  // Jacobi preconditioner z = D^-1 r is never stored: rz = sum r^2 / d, then p = r / d + beta p.
  auto precondDot = [&]() {
    double rz = 0;
    for (int c = 0; c < 3; ++c) {
      const auto& d = mac_.laplacianDiagonal(c);
      const auto& rc = r[c];
      rz += deterministicSum(rc.size(), [&](size_t i) { return rc[i] * rc[i] / (1.0 + k * d[i]); });
    }
    return rz;
  };
  auto updateDirection = [&](double beta) {
    for (int c = 0; c < 3; ++c) {
      const auto& d = mac_.laplacianDiagonal(c);
      const auto& rc = r[c];
      auto& pc = pdir[c];
      forEachIndex(pc.size(), [&](size_t i) { pc[i] = rc[i] / (1.0 + k * d[i]) + beta * pc[i]; });
    }
  };
  double rz = precondDot();
  updateDirection(0.0);
  for (int it = 1; it <= case_.momentumMaxIterations; ++it) {
    const double alpha = rz / mac_.helmholtz(pdir, k, q);
    double rr = 0;
    for (int c = 0; c < 3; ++c) {
      auto &xc = x[c], &rc = r[c];
      const auto &pc = pdir[c], &qc = q[c];
      rr += deterministicSum(xc.size(), [&](size_t i) {
        xc[i] += alpha * pc[i];
        rc[i] -= alpha * qc[i];
        return rc[i] * rc[i];
      });
    }
    const double rNorm = std::sqrt(rr);
    if (!std::isfinite(rNorm))
      throw SimulationError(
          fmt::format("step {}: field 'velocity' became NaN/Inf in the viscous solve", steps_ + 1));
    if (rNorm <= case_.momentumTolerance * bNorm) return it;
    const double rzNew = precondDot();
    updateDirection(rzNew / rz);
    rz = rzNew;
  }
  throw SimulationError(fmt::format(
      "step {}: viscous solve did not reach momentum.tolerance = {} in momentum.max_iterations = "
      "{}",
      steps_ + 1, case_.momentumTolerance, case_.momentumMaxIterations));
}

const StepStats& FluidSolver::step(double dt) {
  const double h = topo_->voxelSize();
  const double nu = case_.kinematicViscosity;
  const size_t n = topo_->cellCount();
  stats_ = StepStats{};
  const auto tStart = Clock::now();

  // 1. Explicit terms: AB2 advection (AB1 on the first step), old pressure gradient, body force.
  for (int f = 0; f < 6; ++f) stepWallShear_[f] = mac_.wallShearStress(u_, f, nu);
  mac_.advection(u_, adv_);
  stats_.secondsAdvection = secondsSince(tStart);
  const auto tViscous = Clock::now();
  double ab0 = 1, ab1 = 0;
  if (steps_ > 0) {
    const double r = dt / dtPrev_;
    ab0 = 1 + 0.5 * r;
    ab1 = 0.5 * r;
  }
  FaceField& gradP = cgProduct_;  // free until the viscous solve
  mac_.gradient(p_, gradP);
  FaceField& lap = work_;
  mac_.laplacian(u_, lap, true);
  for (int a = 0; a < 3; ++a) {
    const double g = case_.bodyForce[a];
    const auto& kind = mac_.kind(a);
    forEachIndex(n, [&](size_t c) {
      if (kind[c] != kUnknown) {
        rhs_[a][c] = 0;
        return;
      }
      const double explicitTerms = -(ab0 * adv_[a][c] - ab1 * advPrev_[a][c]) - gradP[a][c] + g;
      rhs_[a][c] = dt * explicitTerms + nu * dt * lap[a][c] / (h * h);
    });
  }
  if (source_) source_(rhs_, dt);
  // 2. Crank-Nicolson viscous predictor for the increment: (I - nu dt/2 L) du = rhs.
  // Initial guess: the previous increment scaled to this step (increments vary slowly in time).
  const double incrementScale = steps_ > 0 ? dt / dtPrev_ : 0.0;
  for (int a = 0; a < 3; ++a)
    forEachIndex(n, [&](size_t c) { delta_[a][c] *= incrementScale; });
  stats_.momentumIterations = solveViscous(0.5 * nu * dt, rhs_, delta_);
  for (int a = 0; a < 3; ++a)
    forEachIndex(n, [&](size_t c) { u_[a][c] += delta_[a][c]; });
  mac_.extrapolateOutlets(u_);
  for (int f = 0; f < 6; ++f) {
    const Vec3d predictor = mac_.wallShearStress(u_, f, nu);
    for (int a = 0; a < 3; ++a) stepWallShear_[f][a] = 0.5 * (stepWallShear_[f][a] + predictor[a]);
  }
  stats_.secondsViscous = secondsSince(tViscous);
  if (forcing_) {
    const auto tForcing = Clock::now();
    forcing_(u_, dt);
    stats_.secondsForcing = secondsSince(tForcing);
  }
  const auto tPressure = Clock::now();

  // 3. Projection: A phi = -h^2 div(u*) / dt, u = u* - dt grad(phi).
  mac_.divergence(u_, div_);
  forEachIndex(n, [&](size_t c) { poissonRhs_[c] = -h * h * div_[c] / dt; });
  // Initial guess: the previous pressure increment scaled to this step (it varies slowly; this
  // saves about one MGPCG iteration in five).
  const double guessScale = steps_ > 0 ? dt / dtPrev_ : 0.0;
  forEachIndex(n, [&](size_t c) { phi_[c] *= guessScale; });
  const auto ps =
      poisson_->solve(poissonRhs_, phi_, case_.pressureTolerance, case_.pressureMaxIterations);
  stats_.pressureIterations = ps.iterations;
  stats_.pressureResidual = ps.relativeResidual;
  if (!ps.converged)
    throw SimulationError(fmt::format(
        "step {}: pressure solve reached pressure.max_iterations = {} with relative residual {:.3g} "
        "(pressure.tolerance = {})",
        steps_ + 1, case_.pressureMaxIterations, ps.relativeResidual, case_.pressureTolerance));
  mac_.subtractGradient(phi_, dt, u_);
  stats_.secondsPressure = secondsSince(tPressure);
  // 4. Rotational incremental pressure update: p += phi - nu/2 div(u*).
  forEachIndex(n, [&](size_t c) {
    if (topo_->isFluid(int64_t(c))) p_[c] += phi_[c] - 0.5 * nu * div_[c];
  });

  advPrev_.swap(adv_);
  dtPrev_ = dt;
  time_ += dt;
  ++steps_;
  stats_.maxDivergence = maxDivergence();
  stats_.secondsTotal = secondsSince(tStart);
  return stats_;
}

double FluidSolver::stableTimeStep(double cfl, double diffusionMax, const Vec3d& m) const {
  const double h = topo_->voxelSize();
  const double speed = m[0] + m[1] + m[2];
  double dt = speed > 0 ? cfl * h / speed : std::numeric_limits<double>::infinity();
  if (case_.kinematicViscosity > 0) dt = std::min(dt, diffusionMax * h * h / case_.kinematicViscosity);
  return dt;
}

double FluidSolver::cflNumber(double dt, const Vec3d& m) const {
  return dt * (m[0] + m[1] + m[2]) / topo_->voxelSize();
}

double FluidSolver::kineticEnergy() const {
  const double h = topo_->voxelSize();
  double sum = 0;
  for (int a = 0; a < 3; ++a) {
    const auto& kind = mac_.kind(a);
    sum += deterministicSum(u_[a].size(), [&](size_t c) {
      const double w = kind[c] == kUnknown ? 1.0 : (kind[c] == kInactive ? 0.0 : 0.5);
      return w * u_[a][c] * u_[a][c];
    });
  }
  return 0.5 * case_.density * sum * h * h * h;
}

double FluidSolver::maxDivergence() const {
  std::vector<double>& div = divScratch_;
  div.resize(topo_->cellCount());
  mac_.divergence(u_, div);
  return parallelMax(div.size(), [&](size_t c) { return std::abs(div[c]); });
}

Vec3d FluidSolver::wallShearStress(int face) const {
  Vec3d t = mac_.wallShearStress(u_, face, case_.kinematicViscosity);
  for (auto& v : t) v *= case_.density;
  return t;
}

Vec3d FluidSolver::stepWallShearStress(int face) const {
  Vec3d t = stepWallShear_[face];
  for (auto& v : t) v *= case_.density;
  return t;
}

bool FluidSolver::finite(std::string* field) const {
  for (int a = 0; a < 3; ++a) {
    const double m = parallelMax(u_[a].size(), [&](size_t c) {
      return std::isfinite(u_[a][c]) ? std::abs(u_[a][c]) : std::numeric_limits<double>::infinity();
    });
    if (!std::isfinite(m)) {
      if (field) *field = std::string("velocity ") + "xyz"[a];
      return false;
    }
  }
  const double m = parallelMax(p_.size(), [&](size_t c) {
    return std::isfinite(p_[c]) ? std::abs(p_[c]) : std::numeric_limits<double>::infinity();
  });
  if (!std::isfinite(m)) {
    if (field) *field = "pressure";
    return false;
  }
  return true;
}

std::vector<double> FluidSolver::cellCentredVelocity(int a) const {
  std::vector<double> out(topo_->cellCount(), 0.0);
  forEachIndex(out.size(), [&](size_t c) {
    if (!topo_->isFluid(int64_t(c))) return;
    const Coord3 g = topo_->cellCoord(int64_t(c));
    Coord3 q = g;
    q[a] += 1;
    const int64_t hi = topo_->cellIndex(q[0], q[1], q[2]);
    out[c] = 0.5 * (u_[a][c] + (hi >= 0 ? u_[a][hi] : 0.0));
  });
  return out;
}

void FluidSolver::save(CheckpointWriter& out, const std::string& group) const {
  out.put(group + "/cells", std::vector<int64_t>{case_.cells[0], case_.cells[1], case_.cells[2]});
  out.putInt(group + "/fluid_cells", int64_t(topo_->fluidCount()));
  out.putInt(group + "/allocated_cells", int64_t(topo_->cellCount()));
  out.put(group + "/time", time_);
  out.put(group + "/previous_dt", dtPrev_);
  out.putInt(group + "/steps", steps_);
  for (int a = 0; a < 3; ++a) {
    const std::string c = std::to_string(a);
    out.put(group + "/velocity" + c, u_[a]);
    out.put(group + "/advection_previous" + c, advPrev_[a]);
    out.put(group + "/increment" + c, delta_[a]);  // initial guess of the next solve
  }
  out.put(group + "/pressure", p_);
  out.put(group + "/pressure_increment", phi_);
}

void FluidSolver::restore(const CheckpointReader& in, const std::string& group) {
  const std::vector<int64_t> cells = in.ints(group + "/cells");
  const int64_t fluid = in.integer(group + "/fluid_cells");
  const int64_t allocated = in.integer(group + "/allocated_cells");
  if (cells.size() != 3 || cells[0] != case_.cells[0] || cells[1] != case_.cells[1] ||
      cells[2] != case_.cells[2] || fluid != int64_t(topo_->fluidCount()) ||
      allocated != int64_t(topo_->cellCount()))
    throw InputError(fmt::format(
        "checkpoint '{}' was written for a grid of {} x {} x {} cells ({} fluid); this case has "
        "{} x {} x {} ({} fluid)",
        in.path(), cells.size() > 0 ? cells[0] : 0, cells.size() > 1 ? cells[1] : 0,
        cells.size() > 2 ? cells[2] : 0, fluid, case_.cells[0], case_.cells[1], case_.cells[2],
        topo_->fluidCount()));
  time_ = in.real(group + "/time");
  dtPrev_ = in.real(group + "/previous_dt");
  steps_ = long(in.integer(group + "/steps"));
  const size_t n = topo_->cellCount();
  for (int a = 0; a < 3; ++a) {
    const std::string c = std::to_string(a);
    u_[a] = in.reals(group + "/velocity" + c, u_[a].size());
    advPrev_[a] = in.reals(group + "/advection_previous" + c, advPrev_[a].size());
    delta_[a] = in.reals(group + "/increment" + c, delta_[a].size());
  }
  p_ = in.reals(group + "/pressure", n);
  phi_ = in.reals(group + "/pressure_increment", n);
}

size_t FluidSolver::memoryBytes() const {
  const size_t fieldBytes = (8 * 3 + 4) * topo_->cellCount() * sizeof(double);
  return fieldBytes + topo_->memoryBytes() + mac_.memoryBytes() + poisson_->memoryBytes();
}

}  // namespace hfdib
