#include "run/WashcoatScene.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/PngImage.h"
#include "geometry/BodyFrame.h"
#include "geometry/MassProperties.h"
#include "geometry/PoreSize.h"
#include "geometry/SceneWriter.h"
#include "geometry/Shapes.h"
#include "run/CoupledRun.h"
#include "solvers/coupling/CoupledSystem.h"
#include "solvers/dem/DemCase.h"
#include "solvers/dem/DemSystem.h"
#include "solvers/fluid/FluidSolver.h"

namespace hfdib::washcoat {

namespace {
constexpr const char* kWallShape = "washcoat.wall";
double toVolume(std::int64_t units) { return double(units) * kVolumeUnit; }
}  // namespace

WashcoatScene::WashcoatScene(WashcoatSetup setup, std::string outputDir)
    : s_(std::move(setup)), dir_(std::move(outputDir)), sampler_(s_.classes, s_.seed) {}

void WashcoatScene::placeWall(dem::DemCase& dc) {
  LevelSet file;
  try {
    file = LevelSet::read(s_.wallFile, s_.wallGrid);
  } catch (const std::runtime_error& e) {
    throw InputError(fmt::format("washcoat.wall_file '{}': {}", s_.wallFile, e.what()));
  }
  const double dMax = s_.classes.back().diameter, h = s_.h;
  // The coupling needs the band beyond a cell's reach; the particle-wall colloidal forces read
  // the wall's distance at a particle's centre, so the band must also hold the largest radius.
  const double needed = std::max(coupling::cellReach(h), 0.5 * dMax + h);
  if (file.halfWidth() < needed)
    throw InputError(fmt::format(
        "washcoat.wall_file '{}': its narrow band is {:.4g} m wide ({:.3g} voxels of {:.4g} m); "
        "a washcoat run on cells of {:.4g} m with particles up to {:.4g} m needs {:.4g} m: write "
        "it with 'hfdib ct2vdb --half-width {}'",
        s_.wallFile, file.halfWidth(), file.halfWidth() / file.voxelSize(), file.voxelSize(), h,
        dMax, needed, int(std::ceil(needed / file.voxelSize())) + 1));
  if (file.voxelSize() > h * (1 + 1e-9))
    throw InputError(fmt::format(
        "washcoat.wall_file '{}': voxels of {:.4g} m are coarser than the fluid cells ({:.4g} m); "
        "the wall must be at least as fine as the grid it is coupled to (ct2vdb at the scan's "
        "voxel, or coarser fluid cells)",
        s_.wallFile, file.voxelSize(), h));
  // Centred at its centroid (an exact shift of the transform), kept in the file's axes. A level
  // set's voxel centres sit at index x voxel (ct2vdb: voxel i of the scan covers
  // [(i - 1/2) v, (i + 1/2) v]), so the volume's low corner is half a voxel below the file's
  // origin: it goes to washcoat.wall_offset, and a scan as wide as the box fills it exactly
  // (placed at the origin instead, a half-voxel slit along two side walls let the carrier by).
  const MassProperties mass = computeMassProperties(file);
  wallCentre_ = mass.centroid_m + s_.wallOffset + Vec3::Constant(0.5 * file.voxelSize());
  wall_ = translatedLevelSet(file, -mass.centroid_m);
  wallSampler_ = std::make_unique<LevelSetSampler>(wall_);
  const double dMin = s_.classes.front().diameter;
  dem::ContactShape shape = dem::makeContactShape(kWallShape, wall_, 0.25 * dMin, true);
  dc.addShape(kWallShape, std::move(shape));
  const int body = dc.addBody(kWallShape, s_.wallMaterial, wallCentre_, dem::Quat::Identity(),
                              dem::BodyKind::Fixed, "washcoat.wall");
  dc.setCutByBox(size_t(body));
  particles_.assign(1, Particle{});
  // Side walls of the channel (x and y faces that are not periodic) hold the particles in.
  const int material = dc.materialIndex(s_.particleMaterial);
  for (int a = 0; a < 2; ++a) {
    if (s_.periodic[a]) continue;
    for (int side = 0; side < 2; ++side) {
      dem::Wall w;
      w.material = material;
      w.normal = (side ? -1.0 : 1.0) * Vec3::Unit(a);
      w.point = side ? Vec3(Vec3::Unit(a) * s_.box[a]) : Vec3(Vec3::Zero());
      dc.system().addWall(w);
    }
  }
  // One sphere shape per size class, at the coupling's resolution.
  const dem::ShapeResolution resolution = detail::couplingShapes(h);
  for (size_t c = 0; c < s_.classes.size(); ++c) {
    const double d = s_.classes[c].diameter;
    const LevelSet ls = buildLevelSet(SphereShape{0.5 * d}, resolution(d));
    dem::ContactShape sphere = dem::makeContactShape(fmt::format("washcoat.d{}", c), ls, d / 16);
    sphere.sphereRadius = 0.5 * d;
    classShapes_.push_back(sphere.name);
    dc.addShape(classShapes_.back(), std::move(sphere));
  }
}

void WashcoatScene::start(FluidSolver& fluid, dem::DemSystem& dem) {
  // The wall's faces from its surface points (world z of the zero level set).
  const dem::ContactShape& shape = dem.shapes()[dem.bodies()[0].shape];
  zIn_ = 1e300, zOut_ = -1e300;
  for (const SurfacePoint& q : shape.points) {
    zIn_ = std::min(zIn_, q.position_m.z() + wallCentre_.z());
    zOut_ = std::max(zOut_, q.position_m.z() + wallCentre_.z());
  }
  dem_ = &dem;
  const double dMax = s_.classes.back().diameter, h = s_.h;
  if (zIn_ < 1.5 * dMax + 4 * h)
    throw InputError(fmt::format(
        "washcoat.wall_offset: the wall's inlet face is at z = {:.4g} m, which leaves no inlet "
        "channel for particles up to {:.4g} m (needed: z >= {:.4g} m); move the wall down the "
        "box (washcoat.wall_offset) or lengthen domain.size along z",
        zIn_, dMax, 1.5 * dMax + 4 * h));
  if (zOut_ > s_.box[2] - 2 * dMax)
    throw InputError(fmt::format(
        "washcoat.wall_offset: the wall's outlet face at z = {:.4g} m is within 2 particle "
        "diameters of the outlet (z = {:.4g} m); lengthen domain.size along z",
        zOut_, s_.box[2]));
  // The wall's pores at the fluid cells' centres: the pore fraction per depth bin (layers whose
  // centre lies inside the wall) and the through-path check.
  const PoreMask mask = wallPoreMask();
  poreFraction_.assign(s_.bins, 0.0);
  std::vector<long long> samples(s_.bins, 0);
  const double thickness = zOut_ - zIn_;
  for (int k = 0; k < mask.dims[2]; ++k) {
    const double z = zIn_ + (k + 0.5) * h;
    if (z >= zOut_) break;
    const int bin = std::min(s_.bins - 1, int((z - zIn_) / thickness * s_.bins));
    for (int j = 0; j < mask.dims[1]; ++j)
      for (int i = 0; i < mask.dims[0]; ++i) {
        poreFraction_[bin] += mask.pore[mask.index(i, j, k)];
        ++samples[bin];
      }
  }
  for (int b = 0; b < s_.bins; ++b) poreFraction_[b] /= std::max(1LL, samples[b]);
  checkThroughPath(mask);
  lastInjection_ = s_.injectionStart;
  dpLast_ = pressureDrop(fluid);
  logger().info("washcoat: wall from {} ({} voxels of {:.4g} m), faces at z = {:.4g} and "
                "{:.4g} m (thickness {:.4g} m); superficial velocity {:.4g} m/s; slurry d10 / "
                "d50 / d90 = {:.3g} / {:.3g} / {:.3g} m in {} classes, solids fraction {:.3g}; "
                "deposition '{}'",
                s_.wallFile, wall_.activeVoxelCount(), wall_.voxelSize(), zIn_, zOut_, thickness,
                s_.superficialVelocity, s_.sizes.d10, s_.sizes.d50, s_.sizes.d90,
                s_.classes.size(), s_.solidsFraction, s_.stick ? "stick" : "contact");
}

PoreMask WashcoatScene::wallPoreMask() const {
  // 1 where the wall's distance at a fluid cell's centre is positive, over the box across and
  // the layers from the wall's inlet face to past its outlet face.
  const double h = s_.h;
  PoreMask mask;
  mask.dims = {int(std::lround(s_.box[0] / h)), int(std::lround(s_.box[1] / h)),
               std::max(1, int(std::ceil((zOut_ - zIn_) / h)))};
  mask.voxelSize_m = h;
  mask.pore.assign(size_t(mask.dims[0]) * mask.dims[1] * mask.dims[2], 0);
  for (int k = 0; k < mask.dims[2]; ++k)
    for (int j = 0; j < mask.dims[1]; ++j)
      for (int i = 0; i < mask.dims[0]; ++i) {
        const Vec3 x((i + 0.5) * h, (j + 0.5) * h, zIn_ + (k + 0.5) * h);
        mask.pore[mask.index(i, j, k)] = wallSampler_->distance(x - wallCentre_) > 0;
      }
  return mask;
}

void WashcoatScene::checkThroughPath(const PoreMask& mask) {
  // The wall's pore space must connect its faces for the carrier (else exit 2); the
  // percolation diameter is the largest sphere that crosses (geometry/PoreSize.h; the box's
  // sides count as pore there, so it is an upper bound next to side walls).
  const double h = s_.h;
  const std::int32_t r2 = percolationSquaredRadius(mask, squaredDistanceToSolid(mask))[2];
  if (r2 < 0)
    throw InputError(fmt::format(
        "washcoat.wall_file '{}': the wall's pore space does not connect its inlet and outlet "
        "faces (z = {:.4g} and {:.4g} m) at the fluid cells of {:.4g} m: no through-path for the "
        "carrier (percolation diameter 0); use a permeable wall or finer cells",
        s_.wallFile, zIn_, zOut_, h));
  percolationDiameter_ = std::max(0.0, diameterVoxels(r2)) * h;
  logger().info("washcoat: percolation diameter of the wall along the flow {:.3g} m (the largest "
                "sphere that crosses it; d10 = {:.3g} m)",
                percolationDiameter_, s_.sizes.d10);
}

double WashcoatScene::wallGap(const Vec3& x, double radius) const {
  return wallSampler_->distance(x - wallCentre_) - radius;
}

double WashcoatScene::pressureDrop(const FluidSolver& fluid) const {
  // Mean pressure over the fluid cells of the layers two cells upstream of the inlet face and
  // two cells downstream of the outlet face, in Pa.
  const BlockTopology& topo = fluid.topology();
  const std::vector<double>& p = fluid.pressureKinematic();
  const double h = s_.h;
  const int kUp = int(std::floor(zIn_ / h)) - 2, kDown = int(std::floor(zOut_ / h)) + 2;
  double up = 0, down = 0;
  long long nUp = 0, nDown = 0;
  for (size_t c = 0; c < topo.cellCount(); ++c) {
    if (!topo.isFluid(int64_t(c))) continue;
    const Coord3 g = topo.cellCoord(int64_t(c));
    if (!topo.isReal(g)) continue;
    if (g[2] == kUp) up += p[c], ++nUp;
    if (g[2] == kDown) down += p[c], ++nDown;
  }
  if (nUp == 0 || nDown == 0) return 0;
  return s_.fluidDensity * (up / nUp - down / nDown);
}

void WashcoatScene::classify(dem::DemSystem& dem, double time) {
  // Deposited: touching the wall or a deposited particle (gap below contact_gap d), and, unless
  // the particle has stuck ('stick'), slower than rest_speed U. Chains are followed: a particle
  // resting on a deposited one is deposited (a cake grows on the wall).
  auto& bodies = dem.bodies();
  const size_t n = bodies.size();
  const double slow = s_.restSpeed * s_.superficialVelocity;
  std::vector<double> radius(n, 0);
  for (size_t i = 1; i < n; ++i) radius[i] = 0.5 * s_.classes[particles_[i].sizeClass].diameter;
  std::vector<char> deposited(n, 0), candidate(n, 0);
  for (size_t i = 1; i < n; ++i) {
    const bool stuck = s_.stick && particles_[i].deposited;
    candidate[i] = stuck || bodies[i].state.velocity.norm() <= slow;
    if (stuck || (candidate[i] && wallGap(bodies[i].state.position, radius[i]) <=
                                      s_.contactGap * 2 * radius[i]))
      deposited[i] = 1;
  }
  if (s_.stick)  // every touch sticks, whatever the speed
    for (size_t i = 1; i < n; ++i)
      if (!deposited[i] &&
          wallGap(bodies[i].state.position, radius[i]) <= s_.contactGap * 2 * radius[i])
        deposited[i] = 1, candidate[i] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (size_t i = 1; i < n; ++i) {
      if (deposited[i] || !(candidate[i] || s_.stick)) continue;
      for (size_t j = 1; j < n; ++j) {
        if (!deposited[j]) continue;
        const double gap =
            separation(bodies[i].state.position, bodies[j].state.position) - radius[i] - radius[j];
        if (gap <= s_.contactGap * 2 * std::min(radius[i], radius[j])) {
          deposited[i] = 1, grew = true;
          break;
        }
      }
    }
  }
  for (size_t i = 1; i < n; ++i) {
    Particle& q = particles_[i];
    if (deposited[i] && !q.deposited) q.depositTime = time;
    if (!deposited[i]) q.depositTime = -1;
    q.deposited = deposited[i];
    if (s_.stick && q.deposited && bodies[i].kind != dem::BodyKind::Fixed) {
      bodies[i].kind = dem::BodyKind::Fixed;
      bodies[i].state.velocity = Vec3::Zero();
      bodies[i].state.angularMomentum = Vec3::Zero();
    }
  }
}

std::vector<char> WashcoatScene::outletRemovals(const dem::DemSystem& dem) {
  // Out through the outlet: centre within one largest diameter of the outlet face.
  const double zOut = s_.box[2] - s_.classes.back().diameter;
  std::vector<char> remove(dem.bodies().size(), 0);
  for (size_t i = 1; i < dem.bodies().size(); ++i)
    if (dem.bodies()[i].state.position.z() > zOut && !particles_[i].deposited) {
      remove[i] = 1;
      left_.add(particles_[i].volume);
    }
  return remove;
}

void WashcoatScene::inject(const FluidSolver& fluid, dem::DemCase& dc, double time) {
  // The slurry volume the flux brought since the last injection, placed by random sequential
  // addition in a layer next to the inlet (periodic across), as deep as the slurry moved in that
  // time (at least one largest diameter) and moving with the superficial velocity; what cannot
  // be placed now is owed to the next injection.
  const double U = s_.superficialVelocity, area = s_.box[0] * s_.box[1];
  const double since = time - lastInjection_;
  const double due = s_.solidsFraction * U * area * since;
  owed_ += due;
  lastInjection_ = time;
  const double dMax = s_.classes.back().diameter;
  const double z0 = 0.5 * dMax + s_.h, depth = std::max(dMax, U * since);
  dem::DemSystem& dem = dc.system();
  for (int failures = 0; failures < 64;) {
    const int c = sampler_.draw();
    const double d = s_.classes[c].diameter, v = std::numbers::pi / 6 * d * d * d;
    if (owed_ < 0.5 * v) break;  // less than half of this particle is due: next time
    bool placed = false;
    for (int attempt = 0; attempt < 50 && !placed; ++attempt) {
      Vec3 x(0, 0, z0 + sampler_.uniform() * (depth - 0.5 * (dMax - d)));
      for (int a = 0; a < 2; ++a) {
        // Periodic: anywhere across; between side walls: clear of them by a cell.
        const double margin = s_.periodic[a] ? 0.0 : 0.5 * d + s_.h;
        x[a] = margin + sampler_.uniform() * (s_.box[a] - 2 * margin);
      }
      bool clear = true;
      for (size_t j = 1; j < dem.bodies().size() && clear; ++j) {
        const double rj = 0.5 * s_.classes[particles_[j].sizeClass].diameter;
        clear = separation(dem.bodies()[j].state.position, x) > 0.5 * d + rj + 0.1 * s_.h;
      }
      if (!clear) continue;
      const int i = dc.addBody(classShapes_[c], s_.particleMaterial, x, dem::Quat::Identity(),
                               dem::BodyKind::Free, fmt::format("washcoat.particle[{}]", serial_));
      dem.bodies()[i].state.velocity = meanVelocity(fluid, x, 0.5 * d);
      Particle q;
      q.serial = serial_++;
      q.sizeClass = c;
      q.volume = volumeUnits(d);
      q.injectTime = time;
      particles_.push_back(q);
      injected_.add(q.volume);
      owed_ -= v;
      placed = true;
    }
    if (!placed) ++failures;
  }
  // Always less than one particle is left over; more than that and a few injections' worth
  // means the layer is full.
  const double largest = std::numbers::pi / 6 * std::pow(dMax, 3);
  if (owed_ > std::max(4 * due, 2 * largest) && backlogWarnings_++ == 0)
    logger().warn("washcoat: the inlet layer cannot take the feed (owed {:.3g} m^3 of particles, "
                  "{:.3g} injections' worth): lower washcoat.solids_fraction or "
                  "washcoat.injection_every",
                  owed_, owed_ / std::max(due, 1e-300));
}

Vec3 WashcoatScene::meanVelocity(const FluidSolver& fluid, const Vec3& x, double r) const {
  // The mean of the face velocities of the cells whose centres lie within r of x: the carrier's
  // velocity where a particle enters (it starts moving with it).
  const BlockTopology& topo = fluid.topology();
  const FaceField& u = fluid.velocity();
  const double h = s_.h;
  Vec3 sum = Vec3::Zero();
  int n = 0;
  const int reach = int(std::ceil(r / h));
  const Coord3 c{int(std::floor(x[0] / h)), int(std::floor(x[1] / h)), int(std::floor(x[2] / h))};
  for (int k = -reach; k <= reach; ++k)
    for (int j = -reach; j <= reach; ++j)
      for (int i = -reach; i <= reach; ++i) {
        const Vec3 centre((c[0] + i + 0.5) * h, (c[1] + j + 0.5) * h, (c[2] + k + 0.5) * h);
        if ((centre - x).norm() > r) continue;
        const int64_t cell = topo.cellIndex(c[0] + i, c[1] + j, c[2] + k);
        if (cell < 0 || !topo.isFluid(cell)) continue;
        for (int a = 0; a < 3; ++a) sum[a] += u[a][cell];
        ++n;
      }
  return n > 0 ? Vec3(sum / n) : Vec3(0, 0, s_.superficialVelocity);
}

double WashcoatScene::separation(const Vec3& a, const Vec3& b) const {
  Vec3 dx = a - b;
  for (int k = 0; k < 2; ++k)
    if (s_.periodic[k]) dx[k] -= s_.box[k] * std::round(dx[k] / s_.box[k]);
  return dx.norm();
}

void WashcoatScene::afterStep(FluidSolver& fluid, dem::DemCase& dc,
                              coupling::CoupledSystem& coupled) {
  ++steps_;
  if (steps_ % s_.injectionEvery != 0) return;
  const double t = fluid.time();
  time_ = t;
  dem::DemSystem& dem = dc.system();
  classify(dem, t);
  const std::vector<char> remove = outletRemovals(dem);
  const std::vector<int> index = dc.removeBodies(remove);
  std::vector<Particle> kept;
  for (size_t i = 0; i < index.size(); ++i)
    if (index[i] >= 0) kept.push_back(particles_[i]);
  particles_ = std::move(kept);
  if (t >= s_.injectionStart) {
    if (dpClean_ < 0) dpClean_ = pressureDrop(fluid);
    inject(fluid, dc, t);
  }
  coupled.renumberBodies(index);
  dpLast_ = pressureDrop(fluid);
  writeRow(fluid, dem);
}

void WashcoatScene::writeRow(const FluidSolver& fluid, const dem::DemSystem& dem) {
  if (!series_) {
    series_.emplace(dir_ + "/washcoat_series.csv",
                    std::vector<std::string>{"time", "injected", "deposited", "suspended", "left",
                                             "injected_volume_units", "deposited_volume_units",
                                             "suspended_volume_units", "left_volume_units",
                                             "in_wall_volume_units", "pressure_drop_pa"});
  }
  Tally deposited, suspended;
  std::int64_t inWall = 0;
  for (size_t i = 1; i < particles_.size(); ++i) {
    const Particle& q = particles_[i];
    if (q.deposited) {
      deposited.add(q.volume);
      if (dem.bodies()[i].state.position.z() >= zIn_) inWall += q.volume;
    } else {
      suspended.add(q.volume);
    }
  }
  const bool exact = injected_.count == deposited.count + suspended.count + left_.count &&
                     injected_.volume == deposited.volume + suspended.volume + left_.volume;
  balanceExact_.push_back(exact);
  series_->append({fluid.time(), double(injected_.count), double(deposited.count),
                   double(suspended.count), double(left_.count), double(injected_.volume),
                   double(deposited.volume), double(suspended.volume), double(left_.volume),
                   double(inWall), dpLast_});
}

void WashcoatScene::writeSlices(const std::string& dir) const {
  // Two slices, 4 pixels per fluid cell: along the flow (the x-z plane through the middle of y,
  // inlet at the top) and across it (the x-y plane at mid-depth of the wall). Wall grey, deposited
  // catalyst red, suspended particles light red, void white.
  const std::vector<dem::RigidBody>& bodies = dem_->bodies();
  const int px = 4;
  const double h = s_.h, step = h / px;
  const std::array<std::uint8_t, 3> wall{150, 150, 150}, deposit{200, 30, 30},
      suspended{245, 170, 170};
  auto paint = [&](RgbImage& image, auto&& point) {
    for (int v = 0; v < image.height; ++v)
      for (int u = 0; u < image.width; ++u) {
        const Vec3 x = point((u + 0.5) * step, (v + 0.5) * step);
        if (wallSampler_->distance(x - wallCentre_) < 0) image.set(u, v, wall);
        for (size_t i = 1; i < particles_.size() && i < bodies.size(); ++i) {
          const double r = 0.5 * s_.classes[particles_[i].sizeClass].diameter;
          if (separation(bodies[i].state.position, x) < r)
            image.set(u, v, particles_[i].deposited ? deposit : suspended);
        }
      }
  };
  const int nx = int(std::lround(s_.box[0] / step)), ny = int(std::lround(s_.box[1] / step)),
            nz = int(std::lround(s_.box[2] / step));
  RgbImage along(nx, nz);
  paint(along, [&](double a, double b) { return Vec3(a, 0.5 * s_.box[1], b); });
  writePng(dir + "/slice_along_flow.png", along);
  RgbImage across(nx, ny);
  const double zMid = 0.5 * (zIn_ + zOut_);
  paint(across, [&](double a, double b) { return Vec3(a, b, zMid); });
  writePng(dir + "/slice_across_flow.png", across);
}

void WashcoatScene::writeScene(const std::string& dir) const {
  // washcoat_scene.vdb for Blender / Houdini: the wall (`wall`), the deposit as one level set
  // (`particles`, its fog `density`) and as points with radius (`bodies`: P, pscale, id).
  SceneFrame frame;
  frame.time_s = time_;
  frame.wall = translatedLevelSet(wall_, wallCentre_);
  const std::vector<dem::RigidBody>& bodies = dem_->bodies();
  for (size_t i = 1; i < particles_.size() && i < bodies.size(); ++i) {
    if (!particles_[i].deposited) continue;
    SceneBody b;
    b.shape = dem_->shapes()[bodies[i].shape].levelSet;
    b.pose = RigidPose{bodies[i].rotation(), bodies[i].state.position};
    b.id = int(particles_[i].serial);
    frame.bodies.push_back(std::move(b));
  }
  if (frame.bodies.empty()) {
    logger().info("washcoat: no deposit, so no washcoat_scene.vdb");
    return;
  }
  writeSceneVdb(dir + "/washcoat_scene.vdb", frame);
}

WashcoatScene::DepositTally WashcoatScene::writeDeposit(const std::string& dir) const {
  const std::vector<dem::RigidBody>& bodies = dem_->bodies();
  const double thickness = zOut_ - zIn_;
  // deposit.csv: every deposited particle, and the deposit per depth bin for profile.csv.
  std::ostringstream deposit;
  deposit << "serial,x_m,y_m,z_m,diameter_m,depth_m,location,deposit_time_s,inject_time_s\n";
  DepositTally t;
  t.binVolume.assign(s_.bins + 1, 0.0);
  Tally& deposited = t.deposited;
  Tally& suspended = t.suspended;
  Tally& inWall = t.inWall;
  for (size_t i = 1; i < particles_.size() && i < bodies.size(); ++i) {
    const Particle& q = particles_[i];
    if (!q.deposited) {
      suspended.add(q.volume);
      continue;
    }
    deposited.add(q.volume);
    const Vec3& x = bodies[i].state.position;
    const double depth = x.z() - zIn_;
    const bool in = depth >= 0;
    if (in) inWall.add(q.volume);
    const int bin = in ? 1 + std::min(s_.bins - 1, int(depth / thickness * s_.bins)) : 0;
    t.binVolume[bin] += toVolume(q.volume);
    deposit << fmt::format("{},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{},{:.6g},{:.6g}\n", q.serial,
                           x.x(), x.y(), x.z(), s_.classes[q.sizeClass].diameter, depth,
                           in ? "in_wall" : "on_wall", q.depositTime, q.injectTime);
  }
  writeFileAtomic(dir + "/deposit.csv", deposit.str());
  return t;
}

void WashcoatScene::writeParticles(const std::string& dir) const {
  const std::vector<dem::RigidBody>& bodies = dem_->bodies();
  // particles.csv: every particle in the box at the end (deposited or suspended), for images.
  std::ostringstream all;
  all << "serial,x_m,y_m,z_m,diameter_m,speed_m_s,wall_gap_m,deposited\n";
  for (size_t i = 1; i < particles_.size() && i < bodies.size(); ++i) {
    const Vec3& x = bodies[i].state.position;
    const double d = s_.classes[particles_[i].sizeClass].diameter;
    all << fmt::format("{},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{}\n", particles_[i].serial,
                       x.x(), x.y(), x.z(), d, bodies[i].state.velocity.norm(),
                       wallGap(x, 0.5 * d), particles_[i].deposited ? 1 : 0);
  }
  writeFileAtomic(dir + "/particles.csv", all.str());
}

void WashcoatScene::writeProfile(const std::string& dir, const std::vector<double>& binVolume) const {
  // profile.csv: the deposit per depth bin (row 0: on the wall, the layer of 2 d90 above its
  // inlet face).
  const double thickness = zOut_ - zIn_, dMax = s_.classes.back().diameter;
  const double area = s_.box[0] * s_.box[1], binDepth = thickness / s_.bins;
  std::ostringstream profile;
  profile << "depth_lo_m,depth_hi_m,deposit_volume_m3,deposit_fraction,pore_fraction,"
             "pore_filling\n";
  profile << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},1,{:.6g}\n", -2 * dMax, 0.0, binVolume[0],
                         binVolume[0] / (area * 2 * dMax), binVolume[0] / (area * 2 * dMax));
  for (int b = 0; b < s_.bins; ++b) {
    const double v = binVolume[b + 1], cell = area * binDepth;
    profile << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", b * binDepth,
                           (b + 1) * binDepth, v, v / cell, poreFraction_[b],
                           poreFraction_[b] > 0 ? v / (cell * poreFraction_[b]) : 0.0);
  }
  writeFileAtomic(dir + "/profile.csv", profile.str());

}

void WashcoatScene::finish(const std::string& dir) {
  const DepositTally t = writeDeposit(dir);
  writeParticles(dir);
  writeSlices(dir);
  writeScene(dir);
  writeProfile(dir, t.binVolume);
  writeReport(dir, t);
}

void WashcoatScene::writeReport(const std::string& dir, const DepositTally& t) const {
  const Tally& deposited = t.deposited;
  const Tally& suspended = t.suspended;
  const Tally& inWall = t.inWall;
  const double thickness = zOut_ - zIn_;
  const bool exact = std::all_of(balanceExact_.begin(), balanceExact_.end(),
                                 [](char e) { return e != 0; });
  double porosity = 0;
  for (double f : poreFraction_) porosity += f / s_.bins;
  const double mu = s_.viscosity, U = s_.superficialVelocity;
  auto permeability = [&](double dp) { return dp > 0 ? mu * U * thickness / dp : 0.0; };
  auto tally = [](const Tally& x) {
    return nlohmann::json{{"count", x.count}, {"volume_m3", toVolume(x.volume)}};
  };
  nlohmann::json j;
  j["wall"] = {{"file", s_.wallFile},
               {"percolation_diameter_m", percolationDiameter_},
               {"grid", s_.wallGrid},
               {"offset_m", {s_.wallOffset.x(), s_.wallOffset.y(), s_.wallOffset.z()}},
               {"inlet_face_z_m", zIn_},
               {"outlet_face_z_m", zOut_},
               {"thickness_m", thickness},
               {"porosity", porosity}};
  j["flow"] = {{"superficial_velocity_m_s", U},
               {"viscosity_pa_s", mu},
               {"particle_reynolds_d50", s_.fluidDensity * U * s_.sizes.d50 / mu}};
  nlohmann::json classes = nlohmann::json::array();
  for (const SizeClass& c : s_.classes)
    classes.push_back({{"diameter_m", c.diameter},
                       {"volume_share", c.volumeShare},
                       {"number_probability", c.numberProbability}});
  j["slurry"] = {{"d10_m", s_.sizes.d10},
                 {"d50_m", s_.sizes.d50},
                 {"d90_m", s_.sizes.d90},
                 {"solids_fraction", s_.solidsFraction},
                 {"classes", classes},
                 {"deposition", s_.stick ? "stick" : "contact"}};
  j["time_s"] = time_;
  j["box_m"] = {s_.box[0], s_.box[1], s_.box[2]};
  j["injected"] = tally(injected_);
  j["deposited"] = tally(deposited);
  j["suspended"] = tally(suspended);
  j["left_through_outlet"] = tally(left_);
  j["mass_balance_exact"] = exact;
  j["in_wall_fraction"] =
      deposited.volume > 0 ? double(inWall.volume) / double(deposited.volume) : 0.0;
  j["on_wall_fraction"] =
      deposited.volume > 0 ? 1 - double(inWall.volume) / double(deposited.volume) : 0.0;
  j["on_wall_definition"] = "deposited particles whose centre lies above the wall's inlet face "
                            "(z below the lowest point of its surface)";
  j["pressure_drop_clean_pa"] = std::max(dpClean_, 0.0);
  j["pressure_drop_end_pa"] = dpLast_;
  j["permeability_clean_m2"] = permeability(dpClean_);
  j["permeability_end_m2"] = permeability(dpLast_);
  writeFileAtomic(dir + "/washcoat.json", j.dump(2) + "\n");
  logger().info("washcoat: {} particles injected, {} deposited ({:.3g} in the wall by volume), "
                "{} suspended, {} out through the outlet; mass balance {}; pressure drop {:.4g} "
                "Pa (clean {:.4g} Pa); {}/washcoat.json",
                injected_.count, deposited.count, j["in_wall_fraction"].get<double>(),
                suspended.count, left_.count, exact ? "exact" : "BROKEN", dpLast_,
                std::max(dpClean_, 0.0), dir);
  if (!exact)
    throw SimulationError("washcoat: the mass balance injected = deposited + suspended + left "
                          "did not hold at every row of washcoat_series.csv (a bug: report it)");
}

}  // namespace hfdib::washcoat
