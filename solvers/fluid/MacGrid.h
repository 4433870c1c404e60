#pragma once
// Staggered (MAC) discretisation on a sparse block topology.
//
// Pressure lives at cell centres, velocity component a of cell (i,j,k) on the cell's low a-face
// (x = i h for a = x), as in OpenVDB's GRID_STAGGERED convention. A face is
//   unknown  - both adjacent cells are fluid: solved for,
//   fixed    - one adjacent cell is fluid, the other a wall, solid or inlet: value prescribed,
//   outlet   - one adjacent cell is fluid, the other beyond an outlet face: zero normal gradient
//              before projection, then corrected by the projection with p = 0 on the face,
//   inactive - no fluid cell adjacent: holds 0.
// Tangential ghosts across a wall lying half a cell away use u_ghost = 2 u_wall - u (no slip),
// u_ghost = u at an outlet (zero gradient).
#include <array>
#include <memory>
#include <vector>

#include "engine/Topology.h"
#include "solvers/fluid/FluidCase.h"

namespace hfdib {

enum FaceKind : uint8_t { kInactive = 0, kUnknown = 1, kFixed = 2, kOutlet = 3 };

using FaceField = std::array<std::vector<double>, 3>;

class MacGrid {
 public:
  MacGrid(std::shared_ptr<const BlockTopology> topo, const std::array<BoundaryFace, 6>& faces,
          bool vanLeer);

  const BlockTopology& topology() const { return *topo_; }
  std::shared_ptr<const BlockTopology> topologyPtr() const { return topo_; }
  const std::vector<uint8_t>& kind(int a) const { return kind_[a]; }
  double voxelSize() const { return topo_->voxelSize(); }
  /// Box face f (x-, x+, y-, y+, z-, z+) as the case set it.
  const BoundaryFace& boundaryFace(int f) const { return faces_[f]; }
  FaceField makeFaceField() const;

  /// Sets fixed faces to their prescribed values (walls 0 normal velocity, inlets).
  void applyFixedValues(FaceField& u) const;
  /// Outlet faces take the value of the face one cell inside (zero normal gradient).
  void extrapolateOutlets(FaceField& u) const;

  /// out_a = h^2 * Laplacian(u_a) on unknown faces (0 elsewhere). withWalls adds the moving-wall
  /// ghost terms; without them the operator is the homogeneous one (for solution increments).
  void laplacian(const FaceField& u, FaceField& out, bool withWalls) const;
  /// out = in - k * h^2 Laplacian_hom(in) on unknown faces (0 elsewhere): the Crank-Nicolson
  /// Helmholtz operator for velocity increments, with k = nu dt / (2 h^2). Returns in . out
  /// (fused: the CG step needs it), summed in a fixed order.
  double helmholtz(const FaceField& in, double k, FaceField& out) const;
  /// Diagonal of -h^2 * Laplacian at each unknown face (for Jacobi preconditioning).
  const std::vector<uint8_t>& laplacianDiagonal(int a) const { return lapDiag_[a]; }

  /// out_a = div(u u_a) (flux form, m/s^2) on unknown faces.
  void advection(const FaceField& u, FaceField& out) const;
  /// div u (1/s) on fluid cells, 0 elsewhere.
  void divergence(const FaceField& u, std::vector<double>& div) const;
  /// u -= scale * grad(phi) on unknown and outlet faces (phi = 0 on outlet faces).
  void subtractGradient(const std::vector<double>& phi, double scale, FaceField& u) const;
  /// out = grad(phi)_a on unknown and outlet faces (for the explicit pressure term).
  void gradient(const std::vector<double>& phi, FaceField& out) const;

  /// Mean tangential traction exerted by the fluid on box face f (Pa / density, i.e. nu du/dn),
  /// from the scheme's wall flux nu 2 (u1 - u_wall) / h (conservative: in steady channel flow it
  /// balances the body force exactly). Zero components for non-wall faces.
  Vec3d wallShearStress(const FaceField& u, int face, double viscosity) const;

  /// Largest |u_a| over active faces plus boundary velocities, per component.
  Vec3d maxVelocity(const FaceField& u) const;

  /// Ghost value of u_a across a wall met when stepping from cell g along +-b.
  double ghost(int a, int b, int side, const Coord3& g, double u) const;

  size_t memoryBytes() const;

 private:
  std::shared_ptr<const BlockTopology> topo_;
  std::array<BoundaryFace, 6> faces_;
  bool vanLeer_;
  std::array<std::vector<uint8_t>, 3> kind_;
  std::array<std::vector<uint8_t>, 3> lapDiag_;
  // Sparse lists over the boundary only: (face index, value).
  std::array<std::vector<std::pair<int64_t, double>>, 3> lapWall_;     // 2 * sum of wall velocity
  std::array<std::vector<std::pair<int64_t, double>>, 3> fixedValue_;  // prescribed face values
  std::array<std::vector<std::pair<int64_t, int64_t>>, 3> outletSrc_;  // outlet face, inner face
  struct WallStencil {
    std::array<std::vector<int64_t>, 3> faces;  // wall-adjacent faces per component
    size_t cells = 0;                            // wall area in cells
  };
  std::array<WallStencil, 6> walls_;
  void buildWallStencils();
  /// Calls fn(component, face, kind, gradient of phi on that face) for every face.
  template <typename Fn>
  void forEachFaceGradient(const std::vector<double>& phi, Fn&& fn) const;
};

}  // namespace hfdib
