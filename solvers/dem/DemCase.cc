// DemCase: the declarations of the DEM case keys (building: DemCaseBuild.cc, the run loop:
// DemCaseRun.cc).
#include "solvers/dem/DemCase.h"

#include <fmt/format.h>


namespace hfdib::dem {
namespace {

void declareMaterial(ParameterSet& p) {
  ParameterSet m;
  m.declareReal("density", 2500, 1e-6, 1e6, "kg/m^3", "Density of the solid.");
  m.declareReal("youngs_modulus", 1e7, 1.0, 1e13, "Pa", "Young's modulus (Hertz law).");
  m.declareReal("poisson_ratio", 0.25, 0.0, 0.5, "-", "Poisson's ratio (Hertz law).");
  m.declareReal("linear_stiffness", 1e3, 1e-6, 1e12, "N/m",
                "Normal spring stiffness (linear law; a pair combines its two as springs in "
                "series).");
  m.declareReal("restitution", 0.5, 0.001, 1.0, "-",
                "Normal coefficient of restitution (a pair takes the smaller of its two).");
  m.declareReal("friction", 0.5, 0.0, 10.0, "-",
                "Coulomb friction coefficient (a pair takes the smaller of its two).");
  m.declareReal("rolling_friction", 0.0, 0.0, 1.0, "-",
                "Rolling and twisting resistance mu_r (type C, Ai et al. 2011; 0: off; a pair "
                "takes the smaller of its two).");
  m.declareReal("adhesion_energy", 0.0, 0.0, 1e3, "J/m^2",
                "Work of adhesion w: pull-off force 2 pi w R* in contact (DMT-like); 0: none.");
  m.declareReal("adhesion_range", 0.0, 0.0, 1.0, "m",
                "Range beyond contact over which the adhesive pull fades to zero.");
  m.declareReal("hamaker_constant", 0.0, 0.0, 1e-17, "J",
                "Hamaker constant A across the solvent (colloidal van der Waals, with "
                "dem.colloid.enabled; a pair uses sqrt(A_1 A_2) unless a [colloid_pair.NAME] "
                "table overrides it; alumina in water: 3.67e-20); 0: none.");
  m.declareReal("zeta_potential", 0.0, -1.0, 1.0, "V",
                "Surface (zeta) potential for the double-layer repulsion (with "
                "dem.colloid.enabled; alumina at pH 4: +0.03 to +0.05); 0: none.");
  p.declareGroup("material", m, "A solid material of bodies and walls, named by their `material` key.");
}

void declareColloids(ParameterSet& p) {
  p.declareBool("dem.colloid.enabled", false,
                "Colloidal forces between bodies (van der Waals, double layer; docs/COLLOIDS.md) "
                "from the materials' hamaker_constant and zeta_potential.");
  p.declareReal("dem.colloid.ionic_strength", 1e-3, 1e-7, 10.0, "mol/L",
                "Ionic strength of the symmetric electrolyte (sets the Debye length: 9.62 nm at "
                "1e-3 for 1:1 at 25 C).");
  p.declareReal("dem.colloid.temperature", 298.15, 1.0, 1000.0, "K", "Temperature.");
  p.declareReal("dem.colloid.relative_permittivity", 78.5, 1.0, 1000.0, "-",
                "Relative permittivity of the solvent (water: 78.5).");
  p.declareInt("dem.colloid.valence", 1, 1, 4, "-", "Valence z of the z:z electrolyte.");
  p.declareChoice("dem.colloid.van_der_waals", "hamaker", {"hamaker", "derjaguin", "retarded"},
                  "Spheres: exact Hamaker form, Derjaguin form, or Gregory's retarded form "
                  "(other shapes: the plate law, retarded only with 'retarded').");
  p.declareReal("dem.colloid.retardation_wavelength", 100e-9, 1e-9, 1e-5, "m",
                "lambda of the retarded van der Waals form.");
  p.declareChoice("dem.colloid.double_layer", "linear_superposition",
                  {"linear_superposition", "constant_potential"},
                  "Double-layer form: linear superposition or constant potential (Hogg-Healy-"
                  "Fuerstenau).");
  p.declareReal("dem.colloid.minimum_gap", 0.165e-9, 1e-12, 1e-7, "m",
                "Regularisation: the laws are evaluated at max(gap, this), so the force is "
                "constant below it and the contact law takes over at overlap.");
  p.declareReal("dem.colloid.cutoff_debye_lengths", 5.0, 0.5, 50.0, "-",
                "Cut-off: no colloidal force beyond this many Debye lengths of gap (the broad "
                "phase is widened by it; level-set bands of non-spherical shapes too).");
  ParameterSet c;
  c.declareString("material_a", "", "Name of a [material.NAME] table (required).");
  c.declareString("material_b", "", "Name of a [material.NAME] table (required).");
  c.declareReal("hamaker_constant", 0.0, 0.0, 1e-17, "J",
                "Hamaker constant of this material pair across the solvent.");
  p.declareGroup("colloid_pair", c,
                 "Overrides the combined Hamaker constant of a pair of materials (with "
                 "dem.colloid.enabled).");
}

void declareShape(ParameterSet& p) {
  ParameterSet s;
  s.declareChoice("kind", "sphere",
                  {"sphere", "ellipsoid", "spherocylinder", "cylinder", "box", "superquadric",
                   "mesh", "vdb"},
                  "Shape kind; the sizes it needs are named in each size key.");
  s.declareReal("radius", 0.0, 0.0, 1e3, "m", "sphere, spherocylinder, cylinder: radius.");
  s.declareVec3("semi_axes", {0, 0, 0}, 0.0, 1e3, "m",
                "ellipsoid, superquadric: semi-axes along the body x, y, z.");
  s.declareReal("length", 0.0, 0.0, 1e3, "m",
                "spherocylinder: length of the cylindrical part (between the caps); cylinder: "
                "thickness along the axis (body z).");
  s.declareVec3("half_extents", {0, 0, 0}, 0.0, 1e3, "m", "box: half edge lengths along x, y, z.");
  s.declareReal("edge_radius", 0.0, 0.0, 1e3, "m",
                "box, cylinder: radius of the rounded edges (0: sharp).");
  s.declareReal("exponent_ns", 1.0, 0.1, 2.0, "-", "superquadric: north-south exponent e1.");
  s.declareReal("exponent_ew", 1.0, 0.1, 2.0, "-", "superquadric: east-west exponent e2.");
  s.declareString("file", "",
                  "mesh: surface mesh (.stl, .obj, .off, .ply); vdb: .vdb file. Relative to the "
                  "case file's folder.");
  s.declareReal("scale", 1.0, 1e-12, 1e12, "m/unit", "mesh: metres per file unit (1e-3: mm).");
  s.declareChoice("repair", "orient", {"none", "orient", "alpha_wrap"},
                  "mesh: 'none' rejects an open or inconsistently oriented mesh, 'orient' merges, "
                  "orients and fills holes, 'alpha_wrap' wraps a broken mesh (inflates it by ~3e-4 "
                  "of the diagonal; a wrap that comes out hollow, an open surface wrapped on both "
                  "sides, is refused).");
  s.declareString("grid", "", "vdb: name of the level-set grid in the file.");
  s.declareReal("voxels_across", 16, 4, 512, "-",
                "Level-set voxels across the smallest dimension (not vdb: its voxels are kept; "
                "not coupled runs: their level sets have voxel h/2 of the fluid cell h). A mesh "
                "whose level set holds a volume more than 1 % off the mesh's gets a warning.");
  s.declareReal("contact_spacing", 0.0625, 0.01, 1.0, "-",
                "Spacing of the surface contact points, as a fraction of the smallest "
                "dimension (1/16: R/8 for a sphere, the validated default of docs/DEM.md).");
  p.declareGroup("shape", s,
                 "A body shape (level set + surface points), shared by every body naming it. The "
                 "body frame is the centre of mass and the principal axes (meshes and vdb grids "
                 "are moved there).");
}

void declareWall(ParameterSet& p) {
  ParameterSet w;
  w.declareChoice("kind", "plane", {"plane", "box", "levelset"},
                  "plane: the half-space behind `point` against `normal`; box: six planes "
                  "facing into [lo, hi]; levelset: a static level set (negative: solid), e.g. "
                  "'hfdib ct2vdb' output.");
  w.declareVec3("normal", {0, 0, 1}, -1e9, 1e9, "-", "plane: normal pointing into the domain.");
  w.declareVec3("point", {0, 0, 0}, -1e9, 1e9, "m",
                "plane: a point on it; levelset: where the grid's origin is placed.");
  w.declareVec3("lo", {0, 0, 0}, -1e9, 1e9, "m", "box: low corner.");
  w.declareVec3("hi", {0, 0, 0}, -1e9, 1e9, "m", "box: high corner.");
  w.declareString("file", "", "levelset: .vdb file (relative to the case file's folder).");
  w.declareString("grid", "wall", "levelset: grid name in the file.");
  w.declareString("material", "", "Name of a [material.NAME] table (required).");
  p.declareGroup("wall", w, "A static wall.");
}

void declareBody(ParameterSet& p) {
  ParameterSet b;
  b.declareString("shape", "", "Name of a [shape.NAME] table (required).");
  b.declareString("material", "", "Name of a [material.NAME] table (required).");
  b.declareVec3("position", {0, 0, 0}, -1e9, 1e9, "m", "Centre of mass.");
  b.declareVec3("orientation", {0, 0, 0}, -1e3, 1e3, "rad",
                "Rotation vector (axis times angle) taking the body frame to the world.");
  b.declareVec3("velocity", {0, 0, 0}, -1e6, 1e6, "m/s", "Initial (prescribed: constant) velocity.");
  b.declareVec3("angular_velocity", {0, 0, 0}, -1e9, 1e9, "rad/s",
                "Initial (prescribed: constant) angular velocity, world frame.");
  b.declareChoice("kind", "free", {"free", "fixed", "prescribed"},
                  "free: Newton-Euler; fixed: never moves; prescribed: moves with its velocities, "
                  "ignores forces.");
  p.declareGroup("body", b, "One body.");
}

void declarePour(ParameterSet& p) {
  ParameterSet r;
  r.declareString("shape", "", "Name of a [shape.NAME] table (required).");
  r.declareString("material", "", "Name of a [material.NAME] table (required).");
  r.declareInt("count", 1, 1, 10000000, "-", "Number of bodies to place.");
  r.declareReal("volume_fraction", 0.0, 0.0, 0.74, "-",
                "If > 0: place round(volume_fraction x region volume / shape volume) bodies "
                "instead of `count` (e.g. the rheometer's suspension).");
  r.declareVec3("lo", {0, 0, 0}, -1e9, 1e9, "m", "Low corner of the region holding the bodies.");
  r.declareVec3("hi", {0, 0, 0}, -1e9, 1e9, "m", "High corner of the region.");
  r.declareInt("seed", 1, 0, 4294967295LL, "-", "Seed of the random positions and orientations.");
  r.declareReal("max_speed", 0.0, 0.0, 1e6, "m/s",
                "Initial velocities are random with speeds up to this.");
  r.declareInt("max_tries", 1000, 1, 100000000, "-",
               "Random positions tried per body before the pour is reported as not fitting.");
  p.declareGroup("pour", r,
                 "Free bodies placed at random in a box region without overlapping each other, "
                 "the bodies placed before them or the walls (random sequential addition of "
                 "bounding spheres), with random orientations.");
}

}  // namespace

void declareDemParameters(ParameterSet& p) {
  p.declareChoice("dem.law", "hertz", {"linear", "hertz"},
                  "Normal contact law: linear spring-dashpot or Hertz-Mindlin with Tsuji damping.");
  p.declareVec3("dem.gravity", {0, 0, -9.81}, -1e6, 1e6, "m/s^2", "Gravity on the bodies.");
  p.declareInt("dem.steps_per_contact", 50, 10, 1000, "-",
               "Steps per shortest contact duration: the stable DEM step is t_c / this.");
  p.declareReal("dem.reference_speed", 1.0, 1e-6, 1e6, "m/s",
                "Impact speed for the Hertz contact duration (the largest expected; a lower "
                "speed gives a longer t_c and step).");
  p.declareInt("dem.lens_lines", 0, 0, 64, "-",
               "Overlap-volume integration of each curved contact on a grid of this many lines "
               "across (4-64; 0: off): R* becomes Johnson's equivalent radius from the overlap "
               "volume, right for elongated contacts (rods crossing at small angles), where the "
               "mean curvatures are not. 12 gives the volume to ~0.3 %; cached per contact, it adds "
               "~35 % to a dense sphere pack's step.");
  p.declareBool("dem.exact_spheres", true,
                "Shapes of kind \"sphere\" are exact spheres: their contacts with each other and "
                "with plane walls and, in coupled runs, their indicator are computed in closed "
                "form (a few flops) instead of from the level set (false: the level-set paths of "
                "every other shape; the contacts' narrow phase was ~70 % of a lubricated dense "
                "suspension's run, the indicator's lookups ~35 %).");
  p.declareReal("dem.time_step", 0.0, 0.0, 1e3, "s",
                "DEM step; 0: automatic (the stable step). A value above the stable step is an input "
                "error (exit code 2) naming the limit.");
  p.declareReal("dem.overlap_tolerance", 0.01, 0.0, 1.0, "-",
                "Largest initial overlap allowed, as a fraction of the smaller bounding radius.");
  for (int a = 0; a < 3; ++a)
    p.declareBool(fmt::format("dem.periodic_{}", "xyz"[a]), false,
                  fmt::format("Periodic along {} over [box_lo, box_hi].", "xyz"[a]));
  p.declareVec3("dem.box_lo", {0, 0, 0}, -1e9, 1e9, "m", "Low corner of the periodic box.");
  p.declareVec3("dem.box_hi", {0, 0, 0}, -1e9, 1e9, "m", "High corner of the periodic box.");
  p.declareBool("output.scene_vdb", false,
                "Dry DEM runs: also write scene_NNNNN.vdb (bodies as one level set, for "
                "rendering) at each output time.");
  declareMaterial(p);
  declareColloids(p);
  declareShape(p);
  declareWall(p);
  declareBody(p);
  declarePour(p);
}

}  // namespace hfdib::dem
