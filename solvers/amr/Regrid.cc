#include "solvers/amr/Regrid.h"

#include <algorithm>

namespace hfdib {

double maxOverCell(const AmrHierarchy& old, const std::vector<double>& v, int l, const Coord3& c) {
  return combineOverCell(old, v, l, c, [](const std::array<double, 8>& x) {
    return *std::max_element(x.begin(), x.end());
  });
}

AmrHierarchy::Criterion withVorticity(AmrHierarchy::Criterion base, const CompositeFluid& fluid,
                                      double threshold) {
  auto w = std::make_shared<const std::vector<double>>(fluid.vorticityMagnitude());
  auto old = fluid.grid().hierarchyPtr();
  return [base = std::move(base), w, old, threshold](int level, const Coord3& c) {
    return base(level, c) || maxOverCell(*old, *w, level, c) > threshold;
  };
}

std::unique_ptr<CompositeFluid> regridOnVorticity(const CompositeFluid& fluid,
                                                  const AmrHierarchy::Criterion& base,
                                                  double threshold,
                                                  const std::array<BoundaryType, 6>& boundary,
                                                  const CompositeFluidSettings& settings) {
  const AmrHierarchy& h = fluid.grid().hierarchy();
  auto next = AmrHierarchy::build(h.cells(0), h.periodic(), h.voxelSize(0), h.levelCount(),
                                  withVorticity(base, fluid, threshold));
  auto out = std::make_unique<CompositeFluid>(std::make_shared<CompositeGrid>(next, boundary),
                                              settings);
  out->regridFrom(fluid);
  return out;
}

}  // namespace hfdib
