// DemCase construction: materials, shapes, walls, bodies and pours from the case tables, then the
// initial-overlap check (the DEM's own narrow phase) and the time step.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "geometry/BodyFrame.h"
#include "geometry/MeshImport.h"
#include "geometry/Shapes.h"
#include "solvers/dem/DemCase.h"
#include "solvers/dem/DemCaseColloid.h"
#include "solvers/dem/DemCasePour.h"
#include "solvers/dem/NarrowPhase.h"

namespace hfdib::dem {
namespace fs = std::filesystem;
namespace {

Vec3 toVec(const Vec3d& v) { return Vec3(v[0], v[1], v[2]); }

Quat fromRotationVector(const Vec3& r) {
  const double angle = r.norm();
  return angle > 0 ? Quat(Eigen::AngleAxisd(angle, r / angle)) : Quat::Identity();
}

std::string listOf(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

struct ShapeLevelSet {
  LevelSet levelSet;
  double smallest = 0;  ///< smallest dimension, m
};

}  // namespace

struct DemCase::Builder {
  const ParameterSet& p;
  std::string caseDir;
  DemCase& c;
  std::map<std::string, int> materials, shapes;
  std::optional<ColloidOptions> colloids;

  /// "case.toml:12: " where the key was set, else where its table starts.
  std::string at(const std::string& key) const {
    std::string o = p.origin(key);
    if (o.empty()) {
      const auto d1 = key.find('.'), d2 = key.find('.', d1 + 1);
      o = p.groupOrigin(key.substr(0, d1), key.substr(d1 + 1, d2 - d1 - 1));
    }
    return o.empty() ? "" : o + ": ";
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw InputError(at(key) + why);
  }

  int lookup(const std::string& key, const std::string& group,
             const std::map<std::string, int>& known) const {
    const std::string& v = p.getString(key);
    const auto it = known.find(v);
    if (it != known.end()) return it->second;
    const std::string tables = listOf(p.groupInstances(group));
    if (v.empty())
      fail(key, fmt::format("key '{}' is not set; name one of the [{}.NAME] tables ({})", key,
                            group, tables));
    fail(key, fmt::format("key '{}' = \"{}\": no table [{}.{}] in the case (its [{}.NAME] "
                          "tables: {})",
                          key, v, group, v, group, tables));
  }

  std::string resolveFile(const std::string& key) const {
    const std::string& f = p.getString(key);
    if (f.empty()) fail(key, fmt::format("key '{}' is not set (a file is needed)", key));
    fs::path path(f);
    if (path.is_relative() && !caseDir.empty()) path = fs::path(caseDir) / path;
    if (!fs::exists(path))
      fail(key, fmt::format("key '{}' = \"{}\": no such file ({})", key, f, path.string()));
    return path.string();
  }

  void build() {
    buildMaterials();
    colloids = colloidOptions(p);
    configureColloids(p, colloids, materials, *c.system_, [&](const std::string& k) { return at(k); });
    buildShapes();
    buildWalls();
    buildBodies();
    for (const auto& name : p.groupInstances("pour")) buildPour(name);
    if (c.system_->bodies().empty() && !c.coupled_)  // a coupled fluid may run without bodies
      throw InputError("the DEM case has no bodies: add [body.NAME] or [pour.NAME] tables");
    checkInitialOverlaps();
    chooseTimeStep();
  }

  void buildMaterials() {
    for (const auto& name : p.groupInstances("material")) {
      const std::string k = "material." + name + ".";
      Material m;
      m.name = name;
      m.density = p.getReal(k + "density");
      m.youngsModulus = p.getReal(k + "youngs_modulus");
      m.poissonRatio = p.getReal(k + "poisson_ratio");
      m.linearStiffness = p.getReal(k + "linear_stiffness");
      m.restitution = p.getReal(k + "restitution");
      m.friction = p.getReal(k + "friction");
      m.rollingFriction = p.getReal(k + "rolling_friction");
      m.adhesionEnergy = p.getReal(k + "adhesion_energy");
      m.adhesionRange = p.getReal(k + "adhesion_range");
      materials[name] = c.system_->addMaterial(m);
      c.materialNames_.push_back(name);
    }
  }

  ShapeSpec analyticSpec(const std::string& kind, const std::string& k) const {
    const double r = p.getReal(k + "radius"), len = p.getReal(k + "length");
    const double edge = p.getReal(k + "edge_radius");
    if (kind == "sphere") return SphereShape{r};
    if (kind == "ellipsoid") return EllipsoidShape{toVec(p.getVec3(k + "semi_axes"))};
    if (kind == "spherocylinder") return SpherocylinderShape{r, len};
    if (kind == "cylinder") return RoundedCylinderShape{r, len, edge};
    if (kind == "box") return RoundedBoxShape{toVec(p.getVec3(k + "half_extents")), edge};
    return SuperquadricShape{toVec(p.getVec3(k + "semi_axes")), p.getReal(k + "exponent_ns"),
                             p.getReal(k + "exponent_ew")};
  }

  ShapeLevelSet meshLevelSet(const std::string& name, const std::string& k, double across) const {
    MeshImportOptions o;
    o.scale_m_per_unit = p.getReal(k + "scale");
    const std::string repair = p.getString(k + "repair");
    o.repair = repair == "none"     ? MeshRepair::None
               : repair == "orient" ? MeshRepair::OrientAndFill
                                    : MeshRepair::AlphaWrap;
    MeshReport report;
    const TriangleMesh mesh = readMeshFile(resolveFile(k + "file"), o, &report);
    for (const auto& note : report.notes) logger().info("shape.{}: {}", name, note);
    // Coupled: a coarse first build gives the body-frame extent, then the coupling resolution.
    MeshBody body = buildMeshBody(mesh, {resolution ? 4.0 : across, 3});
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Vec3& v : body.bodyMesh.vertices_m) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    const double smallest = (hi - lo).minCoeff();
    if (resolution) body = buildMeshBody(mesh, resolution(smallest));
    return {resolvedMeshLevelSet(name, body, smallest / body.levelSet.voxelSize()), smallest};
  }

  /// The mesh's level set, checked against the exact polyhedron: a volume off by more than
  /// kMeshVolumeWarning is reported (features thinner than a few voxels are lost or thickened),
  /// and so is a body frame that had to follow the level set (buildMeshBody).
  LevelSet resolvedMeshLevelSet(const std::string& name, const MeshBody& body,
                                double voxelsAcross) const {
    constexpr double kMeshVolumeWarning = 0.01;
    const double off = body.resolved.volume_m3 / body.exact.volume_m3 - 1;
    if (std::abs(off) > kMeshVolumeWarning)
      logger().warn(
          "shape.{}: the level set at {:.3g} voxels across holds {:.4g} m^3, {:+.2f} % off the "
          "mesh's {:.4g} m^3 (more than {} %: features thinner than a few voxels are lost or "
          "thickened); raise shape.{}.voxels_across for the mass and the contacts to follow the "
          "mesh",
          name, voxelsAcross, body.resolved.volume_m3, 100 * off, body.exact.volume_m3,
          100 * kMeshVolumeWarning, name);
    if (body.frameShift_m > 0 || body.frameRotation_rad > 0)
      logger().info(
          "shape.{}: the level set's centroid or axes drifted from the mesh's at {:.3g} voxels "
          "across; moved into its own body frame (shift {:.3g} m, rotation {:.3g} rad)",
          name, voxelsAcross, body.frameShift_m, body.frameRotation_rad);
    return body.levelSet;
  }

  /// The analytic shape's resolution: voxels_across (dry DEM) or the coupling's, with a band
  /// wide enough for the colloidal cut-off either way.
  LevelSetResolution analyticResolution(const ShapeSpec& spec, double across) const {
    const double smallest = smallestDimension(spec);
    LevelSetResolution r = resolution ? resolution(smallest) : LevelSetResolution{across, 3};
    r.halfWidthVoxels =
        std::max(r.halfWidthVoxels, colloidBandVoxels(colloids, smallest / r.voxelsAcross));
    return r;
  }

  ShapeLevelSet shapeLevelSet(const std::string& name) const {
    const std::string k = "shape." + name + ".";
    const std::string kind = p.getString(k + "kind");
    const double across = p.getReal(k + "voxels_across");
    try {
      if (kind == "mesh") return meshLevelSet(name, k, across);
      if (kind == "vdb") {
        const std::string& grid = p.getString(k + "grid");
        if (grid.empty()) fail(k + "grid", fmt::format("key '{}grid' is not set", k));
        const BodyFrameLevelSet body = importVdbBody(resolveFile(k + "file"), grid);
        const Aabb b = body.levelSet.bounds();
        const double band = body.levelSet.halfWidth();
        return {body.levelSet, std::max((b.max - b.min).minCoeff() - 2 * band,
                                        body.levelSet.voxelSize())};
      }
      const ShapeSpec spec = analyticSpec(kind, k);
      validateShape(spec);
      return {buildLevelSet(spec, analyticResolution(spec, across)), smallestDimension(spec)};
    } catch (const InputError& e) {
      const std::string msg = e.what();
      if (msg.find("[shape.") != std::string::npos || msg.find("key '") != std::string::npos)
        throw;
      fail(k + "kind", fmt::format("[shape.{}] (kind = \"{}\"): {}", name, kind, msg));
    }
  }

  void buildShapes() {
    for (const auto& name : p.groupInstances("shape")) {
      const ShapeLevelSet s = shapeLevelSet(name);
      const double spacing = p.getReal("shape." + name + ".contact_spacing") * s.smallest;
      ContactShape shape = makeContactShape(name, s.levelSet, spacing);
      if (p.getString("shape." + name + ".kind") == "sphere")
        shape.sphereRadius = p.getReal("shape." + name + ".radius");  // closed-form colloids
      shapes[name] = c.system_->addShape(std::move(shape));
      c.shapeNames_.push_back(name);
    }
  }

  void buildWalls() {
    for (const auto& name : p.groupInstances("wall")) {
      const std::string k = "wall." + name + ".";
      const std::string kind = p.getString(k + "kind");
      Wall w;
      w.material = lookup(k + "material", "material", materials);
      if (kind == "plane") {
        const Vec3 n = toVec(p.getVec3(k + "normal"));
        if (!(n.norm() > 0)) fail(k + "normal", fmt::format("key '{}normal' = [0, 0, 0]: a plane "
                                                            "needs a non-zero normal", k));
        w.normal = n.normalized();
        w.point = toVec(p.getVec3(k + "point"));
        addWall(w, "wall." + name);
      } else if (kind == "box") {
        const Vec3 lo = toVec(p.getVec3(k + "lo")), hi = toVec(p.getVec3(k + "hi"));
        if (!((hi - lo).array() > 0).all())
          fail(k + "hi", fmt::format("[wall.{}] (box): hi must exceed lo on every axis", name));
        for (int f = 0; f < 6; ++f) {
          const int a = f / 2;
          w.normal = (f % 2 ? -1.0 : 1.0) * Vec3::Unit(a);
          w.point = f % 2 ? hi : lo;
          addWall(w, fmt::format("wall.{} ({}_{})", name, "xyz"[a], f % 2 ? "max" : "min"));
        }
      } else {
        w.kind = Wall::Kind::LevelSet;
        w.levelSet = LevelSet::read(resolveFile(k + "file"), p.getString(k + "grid"));
        w.pose.position_m = toVec(p.getVec3(k + "point"));
        if (c.sceneWall_.empty() && w.pose.position_m.norm() == 0) c.sceneWall_ = w.levelSet;
        addWall(w, "wall." + name);
      }
    }
  }
  void addWall(const Wall& w, const std::string& name) {
    c.system_->addWall(w);
    walls_.push_back(w);
    c.wallNames_.push_back(name);
  }

  void addBody(int shape, int material, const Vec3& x, const Quat& q, BodyKind kind,
               const Vec3& v, const Vec3& omega, DemBodyInfo info, const std::string& key) {
    const ContactShape& s = c.system_->shapes()[shape];
    const double mass = p.getReal("material." + info.material + ".density") * s.volume;
    if (!(mass > 0) || !(s.principalMoments.minCoeff() > 0))
      fail(key, fmt::format("{}: shape '{}' gives a non-positive mass ({} kg) or inertia",
                            info.name, info.shape, mass));
    const int i = c.system_->addBody(shape, material, x, q, kind);
    info.where = at(key);
    RigidBody& b = c.system_->bodies()[i];
    if (kind != BodyKind::Fixed) b.state.velocity = v;
    if (kind == BodyKind::Prescribed) b.prescribedOmega = omega;
    if (kind == BodyKind::Free) b.setAngularVelocity(omega);
    c.info_.push_back(std::move(info));
  }

  void buildBodies() {
    for (const auto& name : p.groupInstances("body")) {
      const std::string k = "body." + name + ".";
      const int shape = lookup(k + "shape", "shape", shapes);
      const int material = lookup(k + "material", "material", materials);
      const std::string kind = p.getString(k + "kind");
      addBody(shape, material, toVec(p.getVec3(k + "position")),
              fromRotationVector(toVec(p.getVec3(k + "orientation"))),
              kind == "free" ? BodyKind::Free
                             : kind == "fixed" ? BodyKind::Fixed : BodyKind::Prescribed,
              toVec(p.getVec3(k + "velocity")), toVec(p.getVec3(k + "angular_velocity")),
              {"body." + name, p.getString(k + "shape"), p.getString(k + "material"), ""},
              p.isSet(k + "position") ? k + "position" : k + "shape");
    }
  }

  void buildPour(const std::string& name) {
    const std::string k = "pour." + name + ".";
    PourRequest r;
    r.name = "pour." + name;
    r.shape = lookup(k + "shape", "shape", shapes);
    r.material = lookup(k + "material", "material", materials);
    r.count = p.getInt(k + "count");
    r.lo = toVec(p.getVec3(k + "lo"));
    r.hi = toVec(p.getVec3(k + "hi"));
    if (const double phi = p.getReal(k + "volume_fraction"); phi > 0) {
      const double region = (r.hi - r.lo).cwiseMax(0.0).prod();
      r.count = bodiesForVolumeFraction(phi, region, c.system_->shapes()[r.shape].volume);
      if (r.count < 1)
        fail(k + "volume_fraction",
             fmt::format("[{}]: volume_fraction = {} of the region ({:.4g} m^3) is less than one "
                         "body of [shape.{}] ({:.4g} m^3)",
                         r.name, phi, region, p.getString(k + "shape"),
                         c.system_->shapes()[r.shape].volume));
    }
    r.seed = static_cast<std::uint64_t>(p.getInt(k + "seed"));
    r.maxSpeed = p.getReal(k + "max_speed");
    r.maxTries = p.getInt(k + "max_tries");
    std::vector<PlacedSphere> existing;
    for (const RigidBody& b : c.system_->bodies())
      existing.push_back({b.state.position, c.system_->shapes()[b.shape].boundingRadius});
    const double radius = c.system_->shapes()[r.shape].boundingRadius;
    std::vector<PourBody> placed;
    try {
      placed = pourBodies(r, radius, existing, walls_, periodicBox());
    } catch (const InputError& e) {
      fail(k + (p.getReal(k + "volume_fraction") > 0 ? "volume_fraction" : "count"), e.what());
    }
    for (std::size_t i = 0; i < placed.size(); ++i)
      addBody(r.shape, r.material, placed[i].position, placed[i].orientation, BodyKind::Free,
              placed[i].velocity, Vec3::Zero(),
              {fmt::format("{}[{}]", r.name, i), p.getString(k + "shape"),
               p.getString(k + "material"), ""},
              k + "count");
  }

  PeriodicBox periodicBox() const {
    PeriodicBox box;
    for (int a = 0; a < 3; ++a) box.periodic[a] = p.getBool(fmt::format("dem.periodic_{}", "xyz"[a]));
    box.lo = toVec(p.getVec3("dem.box_lo"));
    box.hi = toVec(p.getVec3("dem.box_hi"));
    return box;
  }

  void checkInitialOverlaps();
  void chooseTimeStep();

  std::vector<Wall> walls_;
  ShapeResolution resolution;  ///< set in coupled runs
};

void DemCase::Builder::checkInitialOverlaps() {
  DemSystem& dem = *c.system_;
  const auto& bodies = dem.bodies();
  const auto& shapesV = dem.shapes();
  std::vector<std::unique_ptr<LevelSetSampler>> samplers;
  for (const ContactShape& s : shapesV) samplers.push_back(std::make_unique<LevelSetSampler>(s.levelSet));
  double spacing = 0;
  for (const ContactShape& s : shapesV) spacing = std::max(spacing, s.spacing);
  NarrowPhaseOptions npo;
  npo.margin = spacing;
  const double tolerance = p.getReal("dem.overlap_tolerance");
  auto placed = [&](int i, const Vec3& shift) {
    const RigidBody& b = bodies[i];
    return PlacedBody{&shapesV[b.shape], RigidPose{b.rotation(), b.state.position + shift},
                      samplers[b.shape].get()};
  };
  double worst = -1;
  std::string worstText, worstWhere;
  int offending = 0;
  // A region's overlap comes from level-set distances, which stop at the band: a deeper overlap
  // reads about the band. Then `deeper` (if given) measures how far the body must move to clear;
  // where nothing does (a level-set wall), the report says "at least".
  auto consider = [&](const std::vector<ContactRegion>& regions, double rSmall, int i,
                      const std::string& b, double band,
                      const std::function<double(const ContactRegion&)>& deeper) {
    const std::string& a = c.info_[i].name;
    for (const ContactRegion& r : regions) {
      double overlap = r.overlap;
      // A pair's overlap is the mean of two depths, either of which may be clamped.
      const bool clamped = overlap >= (deeper ? 0.4 : 0.9) * band;
      if (deeper && clamped) overlap = std::max(overlap, deeper(r));
      const double ratio = overlap / rSmall;
      if (ratio <= tolerance) continue;
      ++offending;
      if (ratio > worst)
        worst = ratio, worstWhere = c.info_[i].where,
        worstText = fmt::format("{} and {} overlap by {}{:.4g} m ({:.4g} of the smaller bounding "
                                "radius)",
                                a, b, clamped && !deeper ? "at least " : "", overlap, ratio);
    }
  };
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  for (const RigidBody& b : bodies) {
    centres.push_back(b.state.position);
    radii.push_back(shapesV[b.shape].boundingRadius);
  }
  for (const CandidatePair& q : findPairs(centres, radii, 0, periodicBox())) {
    if (!bodies[q.i].movesFreely() && !bodies[q.j].movesFreely()) continue;
    const PlacedBody a = placed(q.i, Vec3::Zero()), b = placed(q.j, q.shift);
    consider(contactBodyBody(a, b, npo), std::min(radii[q.i], radii[q.j]), q.i,
             c.info_[q.j].name,
             std::min(a.shape->levelSet.halfWidth(), b.shape->levelSet.halfWidth()),
             [&](const ContactRegion& r) {
               // Either way along the normal (a deep overlap's normal may point either way); in
               // the band's flat interior the normal is undefined: the line of centres then.
               Vec3 n = r.normal;
               if (!(n.norm() > 0.5)) {
                 const Vec3 d = b.pose.position_m - a.pose.position_m;
                 n = d.norm() > 0 ? Vec3(d.normalized()) : Vec3(Vec3::UnitZ());
               }
               return std::min(clearanceAlong(a, b, -n, r.overlap, npo),
                               clearanceAlong(a, b, n, r.overlap, npo));
             });
  }
  std::vector<std::unique_ptr<LevelSetSampler>> wallSamplers;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Wall& wall = walls_[w];
    if (wall.kind == Wall::Kind::LevelSet)
      wallSamplers.push_back(std::make_unique<LevelSetSampler>(wall.levelSet));
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (!bodies[i].movesFreely()) continue;
      if (wall.kind == Wall::Kind::Plane) {
        if (wall.normal.dot(centres[i] - wall.point) > radii[i] + spacing) continue;
        const DistanceField plane(wall.normal, wall.point);
        consider(contactBodyWall(placed(int(i), Vec3::Zero()), plane, npo), radii[i], int(i),
                 c.wallNames_[w], 1e300, nullptr);  // a plane's distance is exact
      } else {
        const DistanceField field(*wallSamplers.back(), wall.pose, wall.levelSet.voxelSize());
        consider(contactBodyWall(placed(int(i), Vec3::Zero()), field, npo), radii[i], int(i),
                 c.wallNames_[w], wall.levelSet.halfWidth(), nullptr);
      }
    }
  }
  if (offending > 0)
    throw InputError(worstWhere +
         fmt::format("initial overlap: {}; dem.overlap_tolerance = {} ({} contact(s) above it). "
                     "Move the bodies apart or raise dem.overlap_tolerance",
                     worstText, tolerance, offending));
}

void DemCase::Builder::chooseTimeStep() {
  DemSystem& dem = *c.system_;
  c.stable_ = dem.stableTimeStep();
  const double explicitStep = p.getReal("dem.time_step");
  c.automatic_ = explicitStep <= 0;
  if (!c.automatic_ && explicitStep > c.stable_)
    fail("dem.time_step",
         fmt::format("key 'dem.time_step' = {} s is above the stable DEM step {:.6g} s (shortest "
                     "contact duration {:.6g} s / dem.steps_per_contact = {}); allowed: (0, "
                     "{:.6g}] s, or 0 for the automatic step",
                     explicitStep, c.stable_, c.stable_ * p.getInt("dem.steps_per_contact"),
                     p.getInt("dem.steps_per_contact"), c.stable_));
  const double end = p.getReal("time.end");
  c.idleStep_ = end > 0 ? end / 1000 : 1.0;  // nothing can touch anything: a thousandth of the run
  c.dtMax_ = p.getReal("time.dt_max");
  const double dt = c.automatic_ ? c.stable_ : explicitStep;
  c.dt_ = std::min(dt > 1e100 ? c.idleStep_ : dt, c.dtMax_);
}

DemCase::DemCase(const ParameterSet& params, const std::string& caseDir,
                 ShapeResolution shapeResolution)
    : coupled_(static_cast<bool>(shapeResolution)) {
  DemOptions o;
  o.law = params.getString("dem.law") == "linear" ? NormalLaw::LinearSpringDashpot
                                                   : NormalLaw::HertzMindlin;
  o.gravity = toVec(params.getVec3("dem.gravity"));
  o.stepsPerContact = static_cast<int>(params.getInt("dem.steps_per_contact"));
  o.referenceSpeed = params.getReal("dem.reference_speed");
  o.lensLines = static_cast<int>(params.getInt("dem.lens_lines"));
  o.closedFormSpheres = params.getBool("dem.exact_spheres");
  if (o.lensLines > 0 && o.lensLines < 4)
    throw InputError(fmt::format("dem.lens_lines = {}: allowed 0 (off) or 4 to 64", o.lensLines));
  law_ = params.getString("dem.law");
  referenceSpeed_ = o.referenceSpeed;
  writeScene_ = params.getBool("output.scene_vdb");
  Builder b{params, caseDir, *this, {}, {}, {}, {}, std::move(shapeResolution)};
  o.box = b.periodicBox();
  for (int a = 0; a < 3; ++a)
    if (o.box.periodic[a] && !(o.box.hi[a] > o.box.lo[a]))
      b.fail(fmt::format("dem.periodic_{}", "xyz"[a]),
             fmt::format("dem.periodic_{} = true needs dem.box_hi > dem.box_lo along {} (got {} "
                         "and {})",
                         "xyz"[a], "xyz"[a], o.box.hi[a], o.box.lo[a]));
  system_ = std::make_unique<DemSystem>(o);
  b.build();
}

DemCase::~DemCase() = default;

namespace {
/// The index of table [group.n] among `names`; InputError listing them if there is none.
int tableIndex(const std::vector<std::string>& names, const std::string& n, const char* group) {
  const auto it = std::find(names.begin(), names.end(), n);
  if (it == names.end())
    throw InputError(fmt::format("{}: no table [{}.{}] in the case (its [{}.NAME] tables: {})",
                                 group, group, n, group, listOf(names)));
  return static_cast<int>(it - names.begin());
}
}  // namespace

void DemCase::addBodies(const std::string& shape, const std::string& material,
                        const std::vector<std::pair<Vec3, Quat>>& poses, const std::string& name,
                        const std::string& where) {
  const int s = tableIndex(shapeNames_, shape, "shape");
  const int m = tableIndex(materialNames_, material, "material");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    system_->addBody(s, m, poses[i].first, poses[i].second, BodyKind::Free);
    info_.push_back({fmt::format("{}[{}]", name, i), shape, material, where});
  }
  updateTimeStep();
}

int DemCase::addShape(const std::string& name, ContactShape shape) {
  if (std::find(shapeNames_.begin(), shapeNames_.end(), name) != shapeNames_.end())
    throw InputError(fmt::format("shape '{}' is defined twice", name));
  const int index = system_->addShape(std::move(shape));
  shapeNames_.push_back(name);
  return index;
}

int DemCase::addBody(const std::string& shape, const std::string& material, const Vec3& position,
                     const Quat& orientation, BodyKind kind, const std::string& name) {
  const int i = system_->addBody(tableIndex(shapeNames_, shape, "shape"),
                                 tableIndex(materialNames_, material, "material"), position,
                                 orientation, kind);
  info_.push_back({name, shape, material, ""});
  updateTimeStep();
  return i;
}

int DemCase::materialIndex(const std::string& name) const {
  return tableIndex(materialNames_, name, "material");
}

std::vector<int> DemCase::removeBodies(const std::vector<char>& remove) {
  const std::vector<int> index = system_->removeBodies(remove);
  std::vector<DemBodyInfo> kept;
  kept.reserve(info_.size());
  for (size_t i = 0; i < info_.size() && i < index.size(); ++i)
    if (index[i] >= 0) kept.push_back(std::move(info_[i]));
  info_ = std::move(kept);
  return index;
}

void DemCase::updateTimeStep() {
  stable_ = system_->stableTimeStep();
  if (automatic_) {
    dt_ = std::min(stable_ > 1e100 ? idleStep_ : stable_, dtMax_);
  } else if (dt_ > stable_) {
    throw InputError(fmt::format("key 'dem.time_step' = {} s is above the stable DEM step "
                                 "{:.6g} s of the bodies placed after the case was read; "
                                 "allowed: (0, {:.6g}] s, or 0 for the automatic step",
                                 dt_, stable_, stable_));
  }
}

}  // namespace hfdib::dem
