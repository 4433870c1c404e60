#pragma once
// Seeding of the rheometer's bodies at volume fractions that random sequential addition (RSA)
// cannot reach (RSA of bounding spheres jams near 0.38 for spheres, far lower for rods and
// platelets): RSA into a box s times taller than the gap, at a bounding-sphere fraction of at
// most ~0.25, then compression in stages. Each stage lowers the top plate, scales every centre's
// z affinely towards z = 0 and relaxes the overlaps this made with DEM steps of a temporary,
// frictionless system (linear springs, no gravity, a velocity quench after every step: a
// quasi-static relaxation) between plane walls at z = 0 and at the new top, periodic along x
// and y; stages before the last relax to a tenth of stageOverlap, the last (at the gap) to
// overlapTolerance. A stage whose compression makes overlaps deeper than stageOverlap, or whose
// relaxation does not converge (or stalls: a jammed packing), is undone and retried with half
// the compression; the next stage's compression is scaled to aim at 0.7 stageOverlap (at most
// doubled). A rheometer case uses it through rheometer.seeding (Rheometer.h).
#include <cstdint>
#include <vector>

#include "solvers/dem/ContactShape.h"
#include "solvers/dem/RigidBody.h"

namespace hfdib::rheology {

struct SeedingRequest {
  double lengthX = 0, lengthY = 0;  ///< the periodic box, m
  double gap = 0;                   ///< H: plates at z = 0 and z = H, m
  long long count = 0;              ///< bodies to place
  std::uint64_t seed = 1;           ///< of the RSA positions and orientations
  long long maxTries = 100000;      ///< RSA: random positions tried per body
  double rsaFraction = 0.25;        ///< bounding-sphere volume fraction of the RSA box
  /// The end state: largest overlap (body-body and body-plate) / bounding radius below this.
  double overlapTolerance = 1e-3;
  /// Largest overlap / bounding radius a compression may make before its relaxation (deeper
  /// ones are undone; also capped at half the level set's narrow band, which must see them).
  double stageOverlap = 0.1;
  int maxStages = 200;              ///< compressions tried, accepted or undone
  long long maxStepsPerStage = 3000;  ///< DEM relaxation steps of one stage
  long long maxSteps = 30000;       ///< DEM relaxation steps of all stages
};

struct BodyPose {
  dem::Vec3 position = dem::Vec3::Zero();          ///< centre of mass, m
  dem::Quat orientation = dem::Quat::Identity();   ///< body -> world
};

struct SeedingResult {
  std::vector<BodyPose> poses;
  double volumeFraction = 0;   ///< N V / (Lx Ly H)
  double maxOverlapRatio = 0;  ///< the DEM's largest overlap / bounding radius at the end
  double heightRatio = 0;      ///< s: height of the RSA box / H
  int stages = 0;              ///< accepted compressions
  int undone = 0;              ///< compressions undone and retried smaller
  long long steps = 0;         ///< DEM relaxation steps
  double seconds = 0;
};

/// Places request.count bodies of `shape` (a copy of a DemSystem's shape; its level set and
/// surface points are used by the relaxation) between the plates without overlap: every
/// centre in (0, H), every overlap below overlapTolerance of the bounding radius. Throws
/// InputError naming rheometer.volume_fraction, the fraction reached and the limit when the
/// compression does not reach H within maxStages stages and maxSteps steps (a fraction near or
/// above random close packing: ~0.64 for spheres, lower for elongated shapes), and InputError
/// from the RSA (bodies that do not fit the tall box, a box narrower than a body).
SeedingResult seedByCompression(const dem::ContactShape& shape, const SeedingRequest& request);

}  // namespace hfdib::rheology
