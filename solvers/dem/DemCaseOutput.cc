// DemCase: its set-up log and its outputs (body_names.csv, bodies_NNNNN.csv, scene_NNNNN.vdb).
#include <fmt/format.h>


#include "engine/Log.h"
#include "engine/Output.h"
#include "geometry/SceneWriter.h"
#include "solvers/dem/DemCase.h"

namespace hfdib::dem {
namespace {

const char* kindName(BodyKind k) {
  return k == BodyKind::Free ? "free" : k == BodyKind::Fixed ? "fixed" : "prescribed";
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

void DemCase::writeSnapshot(const std::string& dir, int index) const {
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
}

}  // namespace hfdib::dem
