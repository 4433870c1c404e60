#pragma once
// Private state of DemSystem shared by DemSystem.cc and DemForces.cc.
#include <tbb/enumerable_thread_specific.h>

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "solvers/dem/BroadPhase.h"
#include "solvers/dem/DemSystem.h"

namespace hfdib::dem {

/// Tangential spring of one contact region, found again next step by its contact point.
struct HistoryEntry {
  Vec3 point = Vec3::Zero();
  Vec3 xi = Vec3::Zero();
  Vec3 rolling = Vec3::Zero();  ///< rolling-resistance spring torque
  /// Johnson's equivalent radius from the overlap volume (lens integration on), the overlap and
  /// normal it was computed at and the steps since; 0: not computed.
  double lensRadius = 0, lensOverlap = 0;
  Vec3 lensNormal = Vec3::Zero();
  int lensAge = 0;
};

inline std::uint64_t historyKey(int a, int b, int shiftCode) {
  return (static_cast<std::uint64_t>(a) << 36) | (static_cast<std::uint64_t>(b) << 5) |
         static_cast<std::uint64_t>(shiftCode);
}

/// Result of one contact region, summed serially afterwards.
struct RegionResult {
  Vec3 point = Vec3::Zero();
  Vec3 forceOnB = Vec3::Zero();
  Vec3 torqueOnB = Vec3::Zero();  // pure couple (rolling resistance)
  double overlap = 0, overlapRatio = 0, elastic = 0;
  Vec3 lubricationOnB = Vec3::Zero();  // no torque (DemSystem::sumResults)
  HistoryEntry history;
};

/// One narrow-phase task: body a with body b (its image at + shift) or with a wall.
struct WorkItem {
  int a = 0, b = -1, wall = -1;  // body a with body b (its image at + shift) or with a wall
  Vec3 shift = Vec3::Zero();
  std::uint64_t key = 0;
};

/// The regions of a work item and the other side's signed distance (for the lens radius).
struct ItemRegions {
  std::vector<ContactRegion> regions;
  DistanceField other{Vec3::UnitZ(), Vec3::Zero()};
  bool closedForm = false;  // exact spheres (DemOptions::closedFormSpheres)
};

/// Velocities predicted to the end of the step (v_half + dt/2 a_old), for damping and friction.
struct Motion {
  Vec3 velocity = Vec3::Zero(), omega = Vec3::Zero(), centre = Vec3::Zero();
  Vec3 at(const Vec3& point) const { return velocity + omega.cross(point - centre); }
};

struct DemSystem::Impl {
  using Samplers = std::vector<std::unique_ptr<LevelSetSampler>>;
  tbb::enumerable_thread_specific<Samplers> samplers;
  std::unordered_map<std::uint64_t, std::vector<HistoryEntry>> history;
  std::vector<LevelSet> sampled;  // shapes, then level-set walls
  std::vector<int> wallSampler;   // per wall: index into sampled, or -1 (plane)
  PairCache contactPairs;         // incremental broad phase of the contacts
  PairCache lubricationPairs;     // and of the coupling's lubrication links (DemSystem::lubricationLinks)
  PairCache colloidPairs;         // and of the colloidal forces (cut-off as margin)

  const LevelSetSampler& sampler(int index) {
    Samplers& local = samplers.local();
    if (local.empty()) {
      local.resize(sampled.size());
      for (std::size_t k = 0; k < sampled.size(); ++k)
        local[k] = std::make_unique<LevelSetSampler>(sampled[k]);
    }
    return *local[index];
  }
};

}  // namespace hfdib::dem
