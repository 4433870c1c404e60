// DemCase: the run loop of a dry granular case and its outputs.
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Output.h"
#include "geometry/SceneWriter.h"
#include "solvers/dem/DemCase.h"

namespace hfdib::dem {
namespace {

const char* kindName(BodyKind k) {
  return k == BodyKind::Free ? "free" : k == BodyKind::Fixed ? "fixed" : "prescribed";
}

double wallSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void DemCase::logSetup() const {
  const DemSystem& dem = *system_;
  std::size_t free = 0;
  for (const RigidBody& b : dem.bodies()) free += b.movesFreely();
  logger().info("DEM ({}): {} bodies ({} free), {} shapes, {} walls, {} law",
                coupled_ ? "coupled to the fluid" : "no fluid", dem.bodies().size(), free,
                dem.shapes().size(), wallNames_.size(), law_);
  for (const ContactShape& s : dem.shapes())
    logger().info("  shape {}: {} surface points at {:.3g} m, bounding radius {:.4g} m, volume "
                  "{:.4g} m^3, level-set voxel {:.3g} m",
                  s.name, s.points.size(), s.spacing, s.boundingRadius, s.volume,
                  s.levelSet.voxelSize());
  if (const ColloidModel* cm = dem.colloids()) {
    const ColloidOptions& o = cm->options();
    logger().info("colloidal forces: Debye length {:.4g} m (I = {} mol/L, T = {} K, eps_r = {}), "
                  "cut-off {:.4g} m, minimum gap {:.4g} m, van der Waals '{}', double layer '{}'",
                  debyeLength(o.electrolyte), o.electrolyte.ionicStrength_molar,
                  o.electrolyte.temperature_K, o.electrolyte.relativePermittivity, cm->cutoff(),
                  o.minimumGap_m, toString(o.vanDerWaals), toString(o.doubleLayer));
  }
  if (coupled_ && stable_ > 1e100)
    logger().info("DEM: one step per fluid step (no contact partners for any free body)");
  else if (coupled_)
    logger().info("DEM sub-steps of at most {:.4g} s per fluid step (stable step: shortest contact "
                  "duration / dem.steps_per_contact at dem.reference_speed = {} m/s)",
                  stable_, referenceSpeed_);
  else if (stable_ > 1e100)
    logger().info("DEM step {:.4g} s (no contact partners for any free body)", dt_);
  else
    logger().info("DEM step {:.4g} s ({}; stable step {:.4g} s = shortest contact duration / "
                  "dem.steps_per_contact at dem.reference_speed = {} m/s)",
                  dt_, automatic_ ? "automatic" : "dem.time_step", stable_, referenceSpeed_);
}

void DemCase::writeBodyNames(const std::string& dir) const {
  std::string names = "id,name,shape,material,kind\n";
  for (std::size_t i = 0; i < info_.size(); ++i)
    names += fmt::format("{},{},{},{},{}\n", i, info_[i].name, info_[i].shape, info_[i].material,
                         kindName(system_->bodies()[i].kind));
  writeFileAtomic(dir + "/body_names.csv", names);
}

void DemCase::writeSnapshot(const std::string& dir, int index, long step) const {
  const DemSystem& dem = *system_;
  std::string csv = "id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n";
  const auto& bodies = dem.bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const BodyState& s = bodies[i].state;
    const Vec3 w = bodies[i].angularVelocity();
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i, s.position.x(),
                       s.position.y(), s.position.z(), s.orientation.w(), s.orientation.x(),
                       s.orientation.y(), s.orientation.z(), s.velocity.x(), s.velocity.y(),
                       s.velocity.z(), w.x(), w.y(), w.z());
  }
  writeFileAtomic(fmt::format("{}/bodies_{:05d}.csv", dir, index), csv);
  if (writeScene_) {
    SceneFrame frame;
    frame.time_s = dem.time();
    frame.wall = sceneWall_;
    for (std::size_t i = 0; i < bodies.size(); ++i)
      frame.bodies.push_back({dem.shapes()[bodies[i].shape].levelSet,
                              RigidPose{bodies[i].rotation(), bodies[i].state.position},
                              bodies[i].state.velocity, bodies[i].angularVelocity(), int(i)});
    writeSceneVdb(fmt::format("{}/scene_{:05d}.vdb", dir, index), frame);
  }
  (void)step;
}

DemRunResult DemCase::run(const std::string& dir, const TimeControl& tc, const OutputControl& oc) {
  DemSystem& dem = *system_;
  const auto start = std::chrono::steady_clock::now();
  writeBodyNames(dir);
  std::vector<std::string> columns{"step", "time", "dt", "kinetic_energy", "potential_energy",
                                   "elastic_energy", "contacts", "max_overlap_ratio", "bodies"};
  const bool colloids = dem.colloids() != nullptr;
  if (colloids)  // pairs within the cut-off, pairs closer than 2 h_min, 2 x that / bodies, J
    columns.insert(columns.end(), {"colloid_pairs", "colloid_bonded", "coordination",
                                   "colloid_energy"});
  CsvSeries series(dir + "/series.csv", columns);
  CsvSeries snapshots(dir + "/snapshots.csv", {"index", "time", "step"});
  long step = 0;
  double dt = dt_;
  auto row = [&] {
    const StepStatistics& st = dem.statistics();
    std::vector<double> values{double(step), dem.time(), dt, dem.kineticEnergy(),
                               dem.potentialEnergy(), dem.elasticEnergy(), double(st.contacts),
                               st.maxOverlapRatio, double(dem.bodies().size())};
    if (colloids) {
      const ColloidStatistics& cs = dem.colloidStatistics();
      values.insert(values.end(), {double(cs.pairs), double(cs.bonded),
                                   2.0 * double(cs.bonded) / double(dem.bodies().size()),
                                   cs.energy});
    }
    series.append(values);
  };
  int index = 0;
  auto snapshot = [&] {
    writeSnapshot(dir, index, step);
    snapshots.append({double(index), dem.time(), double(step)});
    ++index;
  };
  row();
  snapshot();
  double nextOutput = oc.fieldsInterval > 0 ? oc.fieldsInterval : 1e300;
  bool warned = false, lastWritten = true;
  const double end = tc.endTime;
  while (!(tc.maxSteps > 0 && step >= tc.maxSteps) && end - dem.time() > 1e-9 * dt_) {
    dt = std::min(dt_, end - dem.time());
    dem.step(dt);
    ++step;
    lastWritten = false;
    double vmax = 0;
    for (std::size_t i = 0; i < dem.bodies().size(); ++i) {
      const BodyState& s = dem.bodies()[i].state;
      if (!s.position.allFinite() || !s.velocity.allFinite() || !s.angularMomentum.allFinite())
        throw SimulationError(fmt::format(
            "step {} (t = {:.6g} s): the state of {} became NaN/Inf; stopping. Last output: "
            "bodies_{:05d}.csv. Lower dem.time_step or raise dem.steps_per_contact.",
            step, dem.time(), info_[i].name, index - 1));
      vmax = std::max(vmax, s.velocity.norm());
    }
    if (!warned && vmax > 1.5 * referenceSpeed_) {
      warned = true;
      logger().warn("a body moves at {:.3g} m/s, above dem.reference_speed = {} m/s: Hertz "
                    "contacts at this speed are shorter than the step was chosen for; raise "
                    "dem.reference_speed",
                    vmax, referenceSpeed_);
    }
    if (step % oc.seriesEvery == 0) row();
    if (step % oc.progressEvery == 0) {
      const double wall = wallSince(start);
      logger().info("step {:7d}  t {:.5e}  dt {:.3e}  contacts {:6d}  overlap {:.2e}  KE {:.4e}"
                    "  wall {:.1f}s  ETA {:.1f}s",
                    step, dem.time(), dt, dem.statistics().contacts,
                    dem.statistics().maxOverlapRatio, dem.kineticEnergy(), wall,
                    std::max(0.0, wall * (end - dem.time()) / dem.time()));
    }
    if (dem.time() >= nextOutput - 1e-9 * dt_) {
      snapshot();
      lastWritten = true;
      nextOutput += oc.fieldsInterval;
    }
  }
  if (step % oc.seriesEvery != 0) row();
  if (!lastWritten) snapshot();
  DemRunResult r;
  r.steps = step;
  r.time = dem.time();
  r.wallSeconds = wallSince(start);
  return r;
}

}  // namespace hfdib::dem
