// The washcoat slurry's size classes (solvers/washcoat/Slurry.h): the clipped lognormal's deciles,
// volume shares that add up, the volume median at d50 for a symmetric clip, number probabilities
// that favour the small classes, a deterministic sampler, and exact integer volumes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/Errors.h"
#include "solvers/washcoat/Slurry.h"

namespace hfdib::washcoat {
namespace {

TEST(Slurry, ClassesOfTheLognormal) {
  SizeDistribution d;
  d.d50 = 3e-6;
  d.spread = 1.5;
  d.classes = 6;
  const std::vector<SizeClass> c = sizeClasses(d);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_NEAR(d.d10, 3e-6 * std::pow(1.5, -kDecileZ), 1e-18);
  EXPECT_NEAR(d.d90, 3e-6 * std::pow(1.5, kDecileZ), 1e-18);
  double volume = 0, number = 0, below = 0;
  for (const SizeClass& k : c) {
    volume += k.volumeShare, number += k.numberProbability;
    if (k.diameter < d.d50) below += k.volumeShare;
    EXPECT_GE(k.diameter, d.d10);
    EXPECT_LE(k.diameter, d.d90);
  }
  EXPECT_NEAR(volume, 1, 1e-12);
  EXPECT_NEAR(number, 1, 1e-12);
  EXPECT_NEAR(below, 0.5, 1e-12);  // the clip is symmetric in ln d about d50
  // Number probability ~ share / d^3: the smallest class is the most numerous.
  EXPECT_GT(c.front().numberProbability, c.back().numberProbability);
  EXPECT_NEAR(c.front().numberProbability / c.back().numberProbability,
              c.front().volumeShare / c.back().volumeShare *
                  std::pow(c.back().diameter / c.front().diameter, 3),
              1e-9);
}

TEST(Slurry, OneSizeAndBadInput) {
  SizeDistribution one;
  one.spread = 1;
  const std::vector<SizeClass> c = sizeClasses(one);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].diameter, one.d50);
  SizeDistribution bad;
  bad.d10 = 4e-6;
  bad.d90 = 3.5e-6;
  EXPECT_THROW(sizeClasses(bad), InputError);
  SizeDistribution zero;
  zero.d50 = 0;
  EXPECT_THROW(sizeClasses(zero), InputError);
}

TEST(Slurry, SamplerIsDeterministicAndFollowsTheProbabilities) {
  SizeDistribution d;
  const std::vector<SizeClass> c = sizeClasses(d);
  SizeSampler a(c, 7), b(c, 7);
  std::vector<int> count(c.size(), 0);
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const int k = a.draw();
    ASSERT_EQ(k, b.draw());
    ++count[k];
  }
  for (size_t k = 0; k < c.size(); ++k)
    EXPECT_NEAR(double(count[k]) / n, c[k].numberProbability, 0.005) << k;
}

TEST(Slurry, VolumesInExactUnits) {
  const double d = 3e-6;
  const std::int64_t units = volumeUnits(d);
  EXPECT_NEAR(double(units) * kVolumeUnit, std::numbers::pi / 6 * d * d * d, kVolumeUnit);
  EXPECT_EQ(units + units + units, 3 * units);  // integers: sums are exact in any order
}

}  // namespace
}  // namespace hfdib::washcoat
