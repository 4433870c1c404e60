#pragma once
// Random sequential addition for [pour.NAME] tables: bodies placed one after the other at random
// positions of a box region where their bounding sphere touches no earlier body's bounding
// sphere (periodic images included) and no wall, with uniformly random orientations and
// velocities. A spatial hash of cell 2 r_max keeps each try O(1).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "solvers/dem/DemSystem.h"

namespace hfdib::dem {

struct PourRequest {
  std::string name;  ///< "pour.NAME", for messages
  int shape = 0, material = 0;
  long long count = 0;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  std::uint64_t seed = 1;
  double maxSpeed = 0;
  long long maxTries = 1000;  ///< per body
};

struct PlacedSphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
};

struct PourBody {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 velocity = Vec3::Zero();
};

/// The number of bodies of volume shapeVolume that fill volumeFraction of a region:
/// round(volumeFraction x regionVolume / shapeVolume).
inline long long bodiesForVolumeFraction(double volumeFraction, double regionVolume,
                                         double shapeVolume) {
  return std::llround(volumeFraction * regionVolume / shapeVolume);
}

/// Places request.count bodies of bounding radius `radius`. Throws InputError (naming the pour,
/// how many fitted and the tries) when a body finds no free place in maxTries tries, or when the
/// region is narrower than a body.
std::vector<PourBody> pourBodies(const PourRequest& request, double radius,
                                 const std::vector<PlacedSphere>& existing,
                                 const std::vector<Wall>& walls, const PeriodicBox& box);

}  // namespace hfdib::dem
