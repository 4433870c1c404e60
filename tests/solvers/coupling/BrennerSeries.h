#pragma once
// Brenner's (1961, Chem. Eng. Sci. 16:242) exact resistance factors lambda = F / (6 pi mu a v)
// of a sphere of radius a moving normal to a plane at gap h, as series in cosh(al) = 1 + h / a:
//   lambda = 4/3 sinh(al) sum_n n(n+1) / ((2n-1)(2n+3)) (bracket_n(al) - 1).
// The same series as scripts/squeeze_brenner.py (the documented tables); and the squeeze
// tests' reading of their tracks.
#include <cmath>
#include <utility>
#include <vector>

namespace hfdib::test {

template <class Bracket>
double brennerSeries(double gapOverA, Bracket bracket) {
  const double al = std::acosh(1 + gapOverA);
  double sum = 0;
  for (int n = 1; n < 400; ++n) {
    const double term = n * (n + 1.0) / ((2 * n - 1.0) * (2 * n + 3.0)) * (bracket(n, al) - 1);
    sum += term;
    if (std::abs(term) < 1e-14 * std::abs(sum)) break;
  }
  return 4.0 / 3.0 * std::sinh(al) * sum;
}

/// A sphere approaching a rigid no-slip plane.
inline double brennerWall(double gapOverA) {
  return brennerSeries(gapOverA, [](int n, double al) {
    const double num = 2 * std::sinh((2 * n + 1) * al) + (2 * n + 1) * std::sinh(2 * al);
    const double den = 4 * std::pow(std::sinh((n + 0.5) * al), 2) -
                       std::pow((2 * n + 1) * std::sinh(al), 2);
    return num / den;
  });
}

/// A sphere approaching a free surface at distance h: by symmetry, each of two equal spheres
/// approaching each other along their line of centres with a gap 2 h (Maude 1961).
inline double brennerFreeSurface(double gapOverA) {
  return brennerSeries(gapOverA, [](int n, double al) {
    const double num = 4 * std::pow(std::cosh((n + 0.5) * al), 2) +
                       std::pow((2 * n + 1) * std::sinh(al), 2);
    const double den = 2 * std::sinh((2 * n + 1) * al) - (2 * n + 1) * std::sinh(2 * al);
    return num / den;
  });
}

/// A squeeze test's track, (h / a, value) in time order: the value where the track crosses
/// h / a = g, linear between the rows around it (0: not reached).
inline double valueAtGap(const std::vector<std::pair<double, double>>& track, double g) {
  for (size_t i = 1; i < track.size(); ++i)
    if ((track[i - 1].first - g) * (track[i].first - g) <= 0 &&
        track[i - 1].first != track[i].first) {
      const double w = (g - track[i - 1].first) / (track[i].first - track[i - 1].first);
      return track[i - 1].second + w * (track[i].second - track[i - 1].second);
    }
  return 0;
}

}  // namespace hfdib::test
