#pragma once
// Regridding on the flow (issue 8): a new hierarchy from static criteria plus the current
// vorticity, and the state moved onto it (CompositeFluid::regridFrom: conservative transfer,
// then the projection).
#include <array>
#include <memory>

#include "solvers/amr/CompositeFluid.h"

namespace hfdib {

/// The largest value of v (one per leaf of `old`) over the leaves of `old` that meet cell c of
/// level l.
double maxOverCell(const AmrHierarchy& old, const std::vector<double>& v, int l, const Coord3& c);

/// base, or: the cell meets a leaf of fluid's grid where |curl u| > threshold (1/s).
AmrHierarchy::Criterion withVorticity(AmrHierarchy::Criterion base, const CompositeFluid& fluid,
                                      double threshold);

/// The fluid on a new hierarchy of the same box and level count, refined by base and by the
/// current vorticity, with fluid's state moved onto it.
std::unique_ptr<CompositeFluid> regridOnVorticity(const CompositeFluid& fluid,
                                                  const AmrHierarchy::Criterion& base,
                                                  double threshold,
                                                  const std::array<BoundaryType, 6>& boundary,
                                                  const CompositeFluidSettings& settings);

}  // namespace hfdib
