#pragma once
// HFDIB coupling on the MAC grid: the solid indicator lambda of each body on the velocity faces,
// the direct forcing that drives the velocity there to the rigid-body velocity, and the
// hydrodynamic force and torque on each body from that forcing (momentum exchange).
//
// Indicator (project): for each body, the faces of each velocity component inside its bounding
// box are visited (cost ~ body volume, not grid size); the body's signed distance phi and normal
// n at the face centre give lambda = the solid fraction of the face's control volume (a cube of
// edge h) cut by the tangent plane (VolumeFraction.h, exact for a plane), with the plane shifted
// by the mean curvature: over the cell's cross-section the surface departs from its tangent plane
// by (kappa_1 y_1^2 + kappa_2 y_2^2) / 2, on average (kappa_1 + kappa_2) h^2 / 24 towards the
// solid, so phi is replaced by phi + (kappa_1 + kappa_2) h^2 / 24 (kappa_1 + kappa_2 = Laplacian
// of phi, taken once per fluid cell at its centre for its three faces). Without the shift a
// sphere's volume is over-estimated by (h/R)^2 / 4 (1.6 % at 8 cells per diameter, measured);
// with it, see tests/solvers/coupling/test_indicator.cc. Faces with phi > sqrt(3)/2 h are
// skipped (lambda = 0), phi < -sqrt(3)/2 h give 1.
// The body's level set must have a narrow band at least that wide (checked).
//
// Forcing (applyForcing, after the viscous predictor, before the projection): each covered face
// is moved part-way to a target velocity, u <- u + w (t - u) (ForcingMode below). The forcing
// density of a face is f = carried + (u_new - u*) / dt, where `carried` is the previous step's
// w f, added to the viscous right-hand side (addSource), so that at steady state every covered
// face meets its target. A face covered by several bodies is forced by one of them only: the
// body it lies deepest in (smallest phi).
// Force on the body (Uhlmann 2005; Kempe & Froehlich 2012, internal-fluid term):
//   F = -rho sum_faces f_a h^3 e_a + rho d/dt sum_faces lambda u_a h^3 e_a,
//   T = -rho sum (x - X) x f_a h^3 e_a + rho d/dt sum lambda (x - X) x u_a h^3 e_a.
// The second terms (the rate of change of the fluid momentum inside the body) are evaluated by
// differences of successive steps; they make density ratios near 1 stable. Gravity is not put in
// the fluid: the pressure is the dynamic one and buoyancy is added to the body (CoupledCase).
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/Checkpoint.h"
#include "geometry/DenseDistance.h"
#include "geometry/LevelSet.h"
#include "geometry/Shapes.h"
#include "solvers/coupling/ForcingLaw.h"
#include "solvers/fluid/MacGrid.h"

namespace hfdib::coupling {

/// A cell's reach: its centre-to-corner distance sqrt(3)/2 h, the farthest a face's control
/// volume extends from the face centre. Faces farther than this outside a surface are uncut.
inline double cellReach(double h) { return 0.5 * std::sqrt(3.0) * h; }

/// Level-set resolution of a body coupled to the fluid, given the fluid cells across its smallest
/// dimension: voxel h/2 and a band of 4 voxels (2 h), wider than the cell half-diagonal
/// sqrt(3)/2 h that project() requires.
inline LevelSetResolution couplingResolution(double cellsAcross) { return {2 * cellsAcross, 4}; }

struct ImmersedBody {
  LevelSet levelSet;  ///< body frame (instanced: bodies of one shape share it)
  /// Dense mirror of levelSet (same reconstruction, ~5x cheaper lookups); optional.
  const DenseDistance* dense = nullptr;
  /// > 0: the body is an exact sphere of this radius about its centre, and the indicator takes
  /// its distance in closed form instead of from the level set (which still sets the band).
  double sphereRadius = 0;
  RigidPose pose;
  Vec3 velocity = Vec3::Zero();         ///< of the centre, m/s
  Vec3 angularVelocity = Vec3::Zero();  ///< world frame, rad/s
  /// For the implicit body update (ImmersedBoundary::applyForcing): the body's mass (kg; 0, the
  /// default, forces towards the velocities above as given), its inertia tensor in the world
  /// frame, and the non-hydrodynamic force and torque held over the step (weight less
  /// buoyancy). Contacts act afterwards, in the DEM.
  struct Dynamics {
    double mass = 0;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  } dynamics;
  Vec3 at(const Vec3& world) const {
    return velocity + angularVelocity.cross(world - pose.position_m);
  }
};

/// One covered face: its index in the component's field, lambda, and its position relative to
/// the body centre (for the target velocity and the torque arm).
struct CoveredFace {
  int64_t face = 0;
  float lambda = 0;
  float phi = 0;               ///< signed distance of the face centre, m
  float weight = 0;            ///< forcing weight w in [0, 1] (ForcingMode)
  float r[3] = {0, 0, 0};      ///< face centre - body centre, world, m
  float normal[3] = {0, 0, 0}; ///< outward unit normal, world
};

/// How the target velocity t and the weight w of a covered face are set; the face is moved
/// part-way, u <- u + w (t - u).
enum class ForcingMode {
  /// t = U(x), w = lambda: the volume-weighted (fictitious-domain) forcing.
  Volume,
  /// Faces with phi <= 0: t = U(x), w = 1. Faces outside the surface (0 < phi < sqrt(3)/2 h):
  /// t = the quadratic interpolation along the normal through U at the surface point
  /// x_s = x - phi n and the fluid velocity (trilinear) at x_s + 1.5 h n and x_s + 2.5 h n, i.e.
  /// the no-slip condition imposed at the surface itself (linear: Fadlun et al. 2000; the
  /// interface treatment of Municchi & Radl 2017; quadratic: Majumdar, Iaccarino & Durbin 2001),
  /// with w = 1 - phi / (sqrt(3)/2 h), falling to 0
  /// at the edge of the band. The ramp makes the forcing a continuous function of the body's
  /// position: forcing every face with lambda > 0 fully made a face that enters or leaves the band
  /// jump by t - u, which gave force spikes of +-100 % on a sphere moving through the grid and an
  /// instability at small steps (docs/VALIDATION.md). Default.
  Interpolated,
};

struct BodyCover {
  std::array<std::vector<CoveredFace>, 3> faces;
};

struct HydroLoad {
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();  ///< N, N m
  /// First moment of the forcing's force distribution on the body, M_ij = sum r_i F_j (N m; r
  /// from the body centre). Its antisymmetric part is the torque (without the internal-fluid
  /// term); its symmetric traceless part is the body's stresslet (Batchelor 1970), the body's
  /// contribution to the suspension stress, sum S / V (solvers/rheology/). The rate of change of
  /// the inside fluid's first moment is not included (it vanishes on average in steady shear).
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
};

/// Cells to leave out of the fluid grid for static bodies (FluidCase::solid): those whose centre
/// lies deeper than 1.5 h inside one of them, so that all their faces are deeper than
/// sqrt(3)/2 h (lambda = 1: forced to rest anyway). The band around the surface stays active and
/// carries lambda and the forcing; the faces between it and the removed cells are walls at rest.
/// Cost: one distance lookup per cell of each body's bounding box, once. Not thread-safe (the
/// topology is built serially).
std::function<bool(int, int, int)> staticSolidCells(const std::vector<ImmersedBody>& bodies,
                                                    double h);

class ImmersedBoundary {
 public:
  /// kinematicViscosity (m^2/s) sets the band's relaxation time (setBandRelaxation).
  ImmersedBoundary(const MacGrid& mac, double fluidDensity, double kinematicViscosity,
                   ForcingMode mode = ForcingMode::Interpolated);

  /// Rebuilds the indicator of every body (once per fluid step). Throws InputError if a body's
  /// narrow band is narrower than the fluid cell diagonal.
  void project(const std::vector<ImmersedBody>& bodies);
  /// Adds dt times the previous step's forcing (each face's total forcing density, times its
  /// weight) to the viscous right-hand side (FluidSolver::setSource). Carried over like this, the
  /// forcing converges over steps to the one for which the implicit viscous solve itself meets the
  /// targets, so the slip of partial weights and of the viscous predictor (which otherwise grows
  /// with nu dt / h^2) vanishes at steady state.
  void addSource(FaceField& rhs, double dt);
  /// Direct forcing of u towards the bodies' velocities; computes each body's hydrodynamic load
  /// (this step's correction plus the carried-over source). The targets of all bodies are taken
  /// from u before any of them is forced (a probe near another body reads its unforced faces),
  /// then the bodies are forced in parallel: the result does not depend on their order.
  void applyForcing(FaceField& u, double dt, const std::vector<ImmersedBody>& bodies);

  /// A sub-grid lubrication link (solvers/dem/Lubrication.h, GapResistance.h) between body a
  /// and body b (-1: a wall moving at wallVelocity): its resistance R, the load on the pair
  /// (F_a, T_a, F_b, T_b) = -R (U_a, Omega_a, U_b, Omega_b) (torques about the centres; for a
  /// wall the b rows are zero and U_b is wallVelocity), and the arms from each centre to the
  /// gap (for the stresslet). With the implicit update the links' loads at the end-of-step
  /// velocities are solved together with the bodies' equations (backward Euler: stable for
  /// any R dt / m) and added to the loads; a body without dynamics keeps its given velocity.
  /// Set before each step; ignored without dynamics.
  struct Link {
    int a = 0, b = -1, wall = -1;  ///< wall: the DEM wall's index when b = -1
    Vec3 armA = Vec3::Zero(), armB = Vec3::Zero();
    Vec3 wallVelocity = Vec3::Zero();
    Eigen::Matrix<double, 12, 12> resistance = Eigen::Matrix<double, 12, 12>::Zero();
  };
  void setLinks(std::vector<Link> links) { links_ = std::move(links); }

  /// Fades the forcing of faces near another solid surface: weight times 0 within freeCells of
  /// it, 1 beyond fullCells, linear between (fluid cells; both 0: off, the default). Near a
  /// no-slip box wall the distance is the face's from the wall; between two bodies it is half
  /// the gap across the face (pairGapFactor), for faces within a cell's reach inside the owner
  /// and within fullCells + reach of the other surface. The face keeps its lambda. Throws
  /// InputError unless gapFadeValid.
  void setGapFade(double freeCells, double fullCells);
  /// Whether (free, full) is a fade setGapFade accepts: 0 <= free < full, or both 0 (off).
  static bool gapFadeValid(double freeCells, double fullCells) {
    return (freeCells == 0 && fullCells == 0) || (freeCells >= 0 && fullCells > freeCells);
  }

  /// The relaxation time tau of the band's slip law, s: at steady state a face of weight w < 1
  /// (outside the surface) holds u = t - (1 - w)^2 tau / w f (f its forcing density), whatever
  /// the step; faces with w = 1 hold their target exactly. kBandRelaxation h^2 / nu by default;
  /// 0: every covered face holds its target exactly (measured: too much drag, docs/METHOD.md).
  void setBandRelaxation(double tau) { bandRelaxation_ = tau; }
  /// tau = kBandRelaxation h^2 / nu: the steady state that the earlier scheme (tau = dt) had at
  /// nu dt / h^2 = 0.5, where the sub-grid lubrication's cut-offs and the rheometer were
  /// calibrated, now for every step (docs/METHOD.md, docs/VALIDATION.md).
  static constexpr double kBandRelaxation = 0.5;
  static double defaultBandRelaxation(double h, double nu) { return kBandRelaxation * h * h / nu; }

  /// The bodies changed between steps (an open scene's inlet and outlet): new body i was body
  /// previousOf[i] (-1: new). Kept bodies keep what the next step reads (carried sources, inside
  /// momentum); a new one starts as every body does on the first step (no inside-fluid term).
  void renumber(const std::vector<int>& previousOf);
  const std::vector<BodyCover>& covers() const { return covers_; }
  /// The state the next step reads (carried sources, inside momentum; CouplingCheckpoint.cc).
  void save(CheckpointWriter& out, const std::string& g) const;
  void restore(const CheckpointReader& in, const std::string& g);
  const std::vector<HydroLoad>& loads() const { return loads_; }
  /// The links' force on each DEM wall over the last step (indexed by Link::wall; N): the load
  /// a wall takes from the bodies through the sub-grid lubrication, besides the fluid's shear
  /// on it (the rheometer's plates).
  const std::vector<Vec3>& linkWallForces() const { return linkWallForces_; }
  /// sum lambda h^3 over the faces of component a: the body's volume as the grid sees it, m^3.
  double solidVolume(int body, int a = 0) const;

 private:
  BodyCover coverBody(const ImmersedBody& body) const;
  /// Distance from x to the nearest no-slip (wall or inlet) face of the box, m (1e300: none).
  double boxWallDistance(const Vec3& x) const;
  /// The forcing's weight factor of a face at distance d from another solid surface (a box wall
  /// or another body): 0 within gapFree_ of it, 1 beyond gapFull_, linear between (see the .cc).
  double gapFactor(double d) const;
  /// The same factor for a face one body owns at distance phiOwn from its surface and
  /// phiOther from another body's: of half the gap across the face (see the .cc).
  double pairGapFactor(double phiOwn, double phiOther) const;
  /// Gives each face covered by several bodies to one of them, and fades the faces near
  /// another body (see the .cc).
  void assignSharedFaces(const std::vector<ImmersedBody>& bodies);
  /// For each covered face (per body, per component, in cover order): the smallest distance
  /// from another body's surface, where below gapFull_ + sqrt(3)/2 h and the face lies within
  /// that reach inside its own body; else +inf. Periodic images are taken into account.
  std::vector<std::array<std::vector<float>, 3>> otherSurfaceDistances(
      const std::vector<ImmersedBody>& bodies) const;

  /// Target velocity of a covered face and how it moves with the body's velocity: a change
  /// (dU, dOmega) moves it by gain (dU + dOmega x arm)_a (gain 1 and arm r inside the surface;
  /// outside, the weight of the surface point in the interpolation, and its arm).
  struct Target {
    double value = 0;
    float gain = 1;
    float arm[3] = {0, 0, 0};
  };
  /// Target velocities of body b's covered faces of component a (reads u only).
  std::vector<Target> targets(const FaceField& u, int a, const ImmersedBody& body,
                              const std::vector<CoveredFace>& faces) const;
  /// Implicit body update (ImplicitUpdate.cc): the change dV = (dU, dOmega) of body b's
  /// velocities over the step for which its equation of motion, m dU / dt = F(U + dU) + F_ext
  /// (likewise the rotation), holds with the load F that forcing towards the new velocities
  /// gives. F is affine in the change (the targets are): system dV = rhs, 6 x 6 per body.
  /// Forcing towards the velocity the body has at the end of the step, instead of the one it
  /// had at the start, removes the explicit update's one-step lag between fluid and body.
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  /// (U_a, Omega_a, U_b, Omega_b) of a link: start-of-step, plus `change` (the implicit update's
  /// dV) where given; a wall's are (wallVelocity, 0).
  static Vec12 linkVelocities(const Link& l, const std::vector<ImmersedBody>& bodies,
                              const std::vector<Vec6>* change);
  struct BodyEquation {
    Eigen::Matrix<double, 6, 6> system = Eigen::Matrix<double, 6, 6>::Zero();
    Vec6 rhs = Vec6::Zero();
  };
  BodyEquation bodyEquation(const FaceField& u, double dt, size_t b, const ImmersedBody& body,
                            const std::array<std::vector<Target>, 3>& target,
                            bool haveSource) const;
  /// dV of every body (zero without dynamics): each equation alone, or, with links, all of them
  /// in one sparse solve with the links' resistance at the end-of-step velocities.
  std::vector<Vec6> solveBodies(const std::vector<BodyEquation>& equations,
                                const std::vector<ImmersedBody>& bodies, double dt) const;
  /// Moves the targets with the body: value += gain (dU + dOmega x arm)_a.
  static void shiftTargets(std::array<std::vector<Target>, 3>& target, const Vec6& dv);
  /// Adds the links' loads at the end-of-step velocities to loads_ (force, torque, first moment).
  void addLinkLoads(const std::vector<ImmersedBody>& bodies);
  /// Component a of u at a world point, trilinear over the a-faces (missing faces dropped).
  double sample(const FaceField& u, int a, const Vec3& x) const;

  const MacGrid& mac_;
  double density_;
  ForcingMode mode_;
  std::vector<BodyCover> covers_;
  std::array<std::vector<float>, 3> ownerPhi_;  ///< per face: smallest phi so far (assignSharedFaces)
  double gapFree_ = 0, gapFull_ = 0;            ///< gapFactor's bounds, m (0: no fade)
  /// The box's no-slip faces as planes x[axis] = position (set with the fade).
  struct WallPlane {
    int axis = 0;
    double position = 0;
  };
  std::vector<WallPlane> wallPlanes_;
  std::array<std::vector<int>, 3> owner_;       ///< per face: its body, or -1
  std::vector<HydroLoad> loads_;
  std::vector<Vec3> linkWallForces_;
  std::vector<std::array<double, 6>> insideMomentum_;  // previous step: linear, angular
  /// Carried-over forcing of each body: face, density w f (m/s^2), arm r; per component.
  struct SourceFace {
    int64_t face = 0;
    double value = 0;
    float r[3] = {0, 0, 0};
  };
  std::vector<std::array<std::vector<SourceFace>, 3>> sources_;
  FaceField sourceField_;  ///< the carried-over sources by face while forcing (else 0)
  std::array<std::vector<int>, 3> sourceOwner_;  ///< per face: the body of its source, or -1
  /// Writes (set) or clears the carried-over sources and their owners into the face fields.
  void scatterSources(bool set);
  /// Body b's own carried-over source at a face of component a (0 if another body's).
  double carriedSource(int a, int64_t face, size_t b, bool haveSource) const;
  double bandRelaxation_ = 0;  ///< tau of the band's slip law (ForcingLaw.h), s (0: none)
  /// Forces body b's faces towards its targets; returns its load, fills its next sources and
  /// its inside momentum (linear, angular).
  HydroLoad forceBody(FaceField& u, double dt, size_t b,
                      const std::array<std::vector<Target>, 3>& target, bool haveSource,
                      std::array<std::vector<SourceFace>, 3>& next,
                      std::array<double, 6>& inside) const;
  std::vector<HydroLoad> sourceLoads_;  ///< load of the carried-over source this step
  std::vector<Link> links_;
  std::vector<Vec6> velocityChange_;    ///< dV of each body this step (implicit update)
  bool havePrevious_ = false;
  /// Whether body b's inside momentum of a previous step is known (not for a body added since).
  bool hasPrevious(size_t b) const {
    return havePrevious_ && b < insideMomentum_.size() && !std::isnan(insideMomentum_[b][0]);
  }
};

}  // namespace hfdib::coupling
