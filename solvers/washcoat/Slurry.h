#pragma once
// Washcoat slurry: the particle size distribution and where particles enter (docs/WASHCOAT.md).
//
// Sizes: a lognormal volume distribution (what laser diffraction reports for a slurry), median
// d50 and geometric spread sigma_g, clipped to [d10, d90] (by default the lognormal's own
// deciles, d50 sigma_g^-+1.2816), split into `classes` bins equally wide in ln d. Each class is one
// sphere size (the bin's geometric midpoint) with the bin's share of the volume; a particle's
// class is drawn with the number probability (volume share / d^3). One shape per class: the
// level sets are shared by every particle of a class.
#include <cstdint>
#include <random>
#include <vector>

namespace hfdib::washcoat {

struct SizeDistribution {
  double d50 = 3e-6;     ///< volume median diameter, m
  double spread = 1.5;   ///< geometric standard deviation sigma_g (>= 1)
  double d10 = 0, d90 = 0;  ///< clip, m (0: the lognormal's deciles)
  int classes = 6;
};

struct SizeClass {
  double diameter = 0;         ///< m
  double volumeShare = 0;      ///< of the clipped distribution's volume
  double numberProbability = 0;
};

/// The classes of `d` (d10 and d90 filled in when 0). Throws InputError for d50 <= 0, spread < 1,
/// or d10 >= d90, naming washcoat.* keys.
std::vector<SizeClass> sizeClasses(SizeDistribution& d);

/// The inverse standard normal CDF at 0.9: d90 = d50 sigma_g^z90 for a lognormal.
inline constexpr double kDecileZ = 1.2815515655446004;

/// Draws class indices with the number probabilities; deterministic for a seed.
class SizeSampler {
 public:
  SizeSampler(const std::vector<SizeClass>& classes, std::uint64_t seed);
  int draw();
  double uniform() { return uniform_(rng_); }
  std::mt19937_64& engine() { return rng_; }

 private:
  std::mt19937_64 rng_;
  std::discrete_distribution<int> pick_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

/// Volumes are counted in integer units of this (1e-27 m^3 = 1e-9 um^3), so that the mass
/// balance injected = deposited + suspended + left holds exactly, not to round-off.
inline constexpr double kVolumeUnit = 1e-27;
std::int64_t volumeUnits(double diameter);

}  // namespace hfdib::washcoat
