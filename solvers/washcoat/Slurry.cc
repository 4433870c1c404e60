#include "solvers/washcoat/Slurry.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "engine/Errors.h"

namespace hfdib::washcoat {

namespace {
double normalCdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }
}  // namespace

std::vector<SizeClass> sizeClasses(SizeDistribution& d) {
  if (!(d.d50 > 0)) throw InputError(fmt::format("washcoat.d50 = {} m must be > 0", d.d50));
  if (!(d.spread >= 1))
    throw InputError(fmt::format("washcoat.spread = {} must be >= 1 (1: one size)", d.spread));
  const double s = std::log(d.spread);
  if (d.d10 <= 0) d.d10 = d.d50 * std::exp(-kDecileZ * s);
  if (d.d90 <= 0) d.d90 = d.d50 * std::exp(kDecileZ * s);
  if (d.spread == 1 || d.classes == 1 || d.d90 <= d.d10 * (1 + 1e-12)) {
    if (d.d90 < d.d10)
      throw InputError(fmt::format("washcoat.d10 = {} m must be below washcoat.d90 = {} m",
                                   d.d10, d.d90));
    const double one = d.spread == 1 ? d.d50 : std::sqrt(d.d10 * d.d90);
    return {{one, 1.0, 1.0}};
  }
  if (!(d.d10 < d.d50 && d.d50 < d.d90))
    throw InputError(fmt::format("washcoat.d10 = {} m, d50 = {} m, d90 = {} m must increase",
                                 d.d10, d.d50, d.d90));
  const double lo = std::log(d.d10), hi = std::log(d.d90), mu = std::log(d.d50);
  std::vector<SizeClass> out(d.classes);
  double volume = 0, number = 0;
  for (int c = 0; c < d.classes; ++c) {
    const double a = lo + (hi - lo) * c / d.classes, b = lo + (hi - lo) * (c + 1) / d.classes;
    out[c].diameter = std::exp(0.5 * (a + b));
    out[c].volumeShare = normalCdf((b - mu) / s) - normalCdf((a - mu) / s);
    volume += out[c].volumeShare;
  }
  for (SizeClass& c : out) {
    c.volumeShare /= volume;
    c.numberProbability = c.volumeShare / std::pow(c.diameter, 3);
    number += c.numberProbability;
  }
  for (SizeClass& c : out) c.numberProbability /= number;
  return out;
}

SizeSampler::SizeSampler(const std::vector<SizeClass>& classes, std::uint64_t seed) : rng_(seed) {
  std::vector<double> w;
  for (const SizeClass& c : classes) w.push_back(c.numberProbability);
  pick_ = std::discrete_distribution<int>(w.begin(), w.end());
}

int SizeSampler::draw() { return pick_(rng_); }

std::int64_t volumeUnits(double diameter) {
  return std::llround(std::numbers::pi / 6 * diameter * diameter * diameter / kVolumeUnit);
}

}  // namespace hfdib::washcoat
