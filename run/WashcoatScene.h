#pragma once
// What a washcoating run keeps between its steps (run/WashcoatRun.cc; docs/WASHCOAT.md): the
// wall as a fixed body of the coupled run, the feed at the inlet, the removal at the outlet, the
// deposit, the mass balance and the report.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/Output.h"
#include "engine/Parameters.h"
#include "geometry/LevelSet.h"
#include "geometry/PoreSize.h"
#include "solvers/washcoat/Slurry.h"

namespace hfdib {
class FluidSolver;
namespace coupling {
class CoupledSystem;
}
namespace dem {
class DemCase;
class DemSystem;
}
}  // namespace hfdib

namespace hfdib::washcoat {

/// The washcoat.* keys and the facts of the fluid case they need, read once.
struct WashcoatSetup {
  std::string wallFile, wallGrid, wallMaterial, particleMaterial;
  Vec3 wallOffset = Vec3::Zero();
  SizeDistribution sizes;
  std::vector<SizeClass> classes;
  double solidsFraction = 0.02, injectionStart = 0, restSpeed = 0.01, contactGap = 0.02;
  long long injectionEvery = 5;
  std::uint64_t seed = 1;
  bool stick = false;
  int bins = 10;
  double superficialVelocity = 0, h = 0, viscosity = 0, fluidDensity = 0;  ///< U, m/s; m; Pa s
  std::array<double, 3> box{};                                              ///< m
  std::array<bool, 2> periodic{false, false};                               ///< x, y
};

/// Counts and volumes (integer units of kVolumeUnit) of one state of the slurry.
struct Tally {
  long long count = 0;
  std::int64_t volume = 0;
  void add(std::int64_t v) { ++count, volume += v; }
};

class WashcoatScene {
 public:
  WashcoatScene(WashcoatSetup setup, std::string outputDir);
  /// Reads the wall, adds it as a fixed body and a sphere shape per size class.
  void placeWall(dem::DemCase& dc);
  /// The wall's faces, the pore fraction per depth bin, and the outputs' first rows.
  void start(FluidSolver& fluid, dem::DemSystem& dem);
  /// Every washcoat.injection_every steps: deposit check, outlet removal, injection, a row.
  void afterStep(FluidSolver& fluid, dem::DemCase& dc, coupling::CoupledSystem& coupled);
  /// washcoat.json, deposit.csv, particles.csv, profile.csv, the slices and the scene (atomic).
  void finish(const std::string& dir);

 private:
  struct Particle {
    long long serial = 0;
    int sizeClass = 0;
    std::int64_t volume = 0;
    bool deposited = false;
    double depositTime = -1, injectTime = 0;
  };
  /// Centre distance with the minimum image across periodic x and y.
  double separation(const Vec3& a, const Vec3& b) const;
  void classify(dem::DemSystem& dem, double time);
  std::vector<char> outletRemovals(const dem::DemSystem& dem);
  void inject(const FluidSolver& fluid, dem::DemCase& dc, double time);
  Vec3 meanVelocity(const FluidSolver& fluid, const Vec3& x, double r) const;
  void writeRow(const FluidSolver& fluid, const dem::DemSystem& dem);
  double pressureDrop(const FluidSolver& fluid) const;
  /// The deposit's tallies and its volume per depth bin (row 0: on the wall).
  struct DepositTally {
    Tally deposited, suspended, inWall;
    std::vector<double> binVolume;
  };
  /// deposit.csv; returns the tallies.
  DepositTally writeDeposit(const std::string& dir) const;
  /// particles.csv: every particle in the box.
  void writeParticles(const std::string& dir) const;
  /// profile.csv.
  void writeProfile(const std::string& dir, const std::vector<double>& binVolume) const;
  /// washcoat.json and the closing log line; SimulationError if the balance ever broke.
  void writeReport(const std::string& dir, const DepositTally& t) const;
  /// slice_along_flow.png, slice_across_flow.png.
  void writeSlices(const std::string& dir) const;
  /// washcoat_scene.vdb: the wall, the deposit as a level set and as points.
  void writeScene(const std::string& dir) const;
  double wallGap(const Vec3& x, double radius) const;
  /// The wall's pores at the fluid cells' centres between its faces.
  PoreMask wallPoreMask() const;
  /// InputError when the mask's pores do not connect the wall's faces; sets percolationDiameter_.
  void checkThroughPath(const PoreMask& mask);

  WashcoatSetup s_;
  std::string dir_;
  LevelSet wall_;   ///< in the body frame of the wall body (centred)
  Vec3 wallCentre_ = Vec3::Zero();
  std::unique_ptr<LevelSetSampler> wallSampler_;
  double zIn_ = 0, zOut_ = 0;  ///< the wall's inlet and outlet faces, m
  double percolationDiameter_ = 0;  ///< of the wall's pores along z, m
  std::vector<double> poreFraction_;  ///< per depth bin
  std::vector<std::string> classShapes_;
  std::vector<Particle> particles_;  ///< per DEM body (index 0: the wall, unused)
  SizeSampler sampler_;
  Tally injected_, left_;
  double owed_ = 0;          ///< slurry volume due at the inlet, not yet placed, m^3
  double lastInjection_ = -1;
  long long steps_ = 0, serial_ = 0, backlogWarnings_ = 0;
  double dpClean_ = -1, dpLast_ = 0, time_ = 0;
  std::optional<CsvSeries> series_;
  std::vector<char> balanceExact_;
  const dem::DemSystem* dem_ = nullptr;
};

}  // namespace hfdib::washcoat
