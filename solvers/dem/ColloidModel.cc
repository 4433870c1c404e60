#include "solvers/dem/ColloidModel.h"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/Errors.h"

namespace hfdib::dem {

struct ColloidModel::Samplers {
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<LevelSetSampler>>> perThread;
  const std::vector<std::unique_ptr<LevelSetSampler>>& local(
      const std::vector<ContactShape>& shapes) {
    auto& v = perThread.local();
    if (v.size() != shapes.size()) {
      v.clear();
      for (const ContactShape& s : shapes) v.push_back(std::make_unique<LevelSetSampler>(s.levelSet));
    }
    return v;
  }
};

ColloidModel::ColloidModel(const ColloidOptions& options)
    : options_(options), samplers_(std::make_unique<Samplers>()) {}
ColloidModel::~ColloidModel() = default;

void ColloidModel::setMaterial(int material, double hamaker, double zeta) {
  if (!(hamaker >= 0))
    throw InputError(fmt::format("colloidal forces: material {}: the Hamaker constant must be >= "
                                 "0 J (got {})", material, hamaker));
  materials_[material] = {hamaker, zeta};
  materialCount_ = 0;
}

void ColloidModel::setPairHamaker(int a, int b, double hamaker) {
  if (!(hamaker >= 0))
    throw InputError(fmt::format("colloidal forces: materials {} and {}: the Hamaker constant "
                                 "must be >= 0 J (got {})", a, b, hamaker));
  pairHamaker_[{std::min(a, b), std::max(a, b)}] = hamaker;
  materialCount_ = 0;
}

void ColloidModel::prepare(int materials, const std::vector<ContactShape>& shapes) {
  auto param = [&](int m) {
    const auto it = materials_.find(m);
    return it == materials_.end() ? std::pair<double, double>{0, 0} : it->second;
  };
  laws_.assign(std::size_t(materials) * materials, ColloidLaw{});
  cutoff_ = 0;
  bool any = false;
  for (int a = 0; a < materials; ++a)
    for (int b = 0; b < materials; ++b) {
      const auto [ha, za] = param(a);
      const auto [hb, zb] = param(b);
      const auto over = pairHamaker_.find({std::min(a, b), std::max(a, b)});
      const double hamaker = over != pairHamaker_.end() ? over->second : std::sqrt(ha * hb);
      ColloidLaw& l = laws_[a * materials + b];
      l = makeColloidLaw(hamaker, za, zb, options_);
      if (l.active()) cutoff_ = std::max(cutoff_, l.cutoff), any = true;
    }
  for (const ContactShape& s : shapes) {
    if (!any || s.sphereRadius > 0) continue;  // spheres use the closed forms
    const double band = s.levelSet.halfWidth() - s.levelSet.voxelSize();
    if (cutoff_ > band)
      throw InputError(fmt::format(
          "colloidal forces: the cut-off {:.4g} m does not fit inside the narrow band of shape "
          "'{}' (half width {:.4g} m less one voxel); lower the cut-off (Debye lengths) or use "
          "coarser voxels / a wider band for this shape",
          cutoff_, s.name, s.levelSet.halfWidth()));
  }
  materialCount_ = materials;
  samplers_ = std::make_unique<Samplers>();
}

const ColloidLaw& ColloidModel::law(int a, int b) const { return laws_[a * materialCount_ + b]; }

double ColloidModel::oscillationTime(int ma, int mb, const ContactShape& a, const ContactShape& b,
                                     double effectiveMass) const {
  const ColloidLaw& l = law(ma, mb);
  if (!l.active()) return 1e300;
  const double ra = a.sphereRadius > 0 ? a.sphereRadius : a.boundingRadius;
  const double rb = b.sphereRadius > 0 ? b.sphereRadius : b.boundingRadius;
  const double k = sphereStiffnessBound(l, ra, rb);
  return k > 0 ? std::numbers::pi * std::sqrt(effectiveMass / k) : 1e300;
}

std::vector<ColloidPairForce> ColloidModel::evaluate(const std::vector<ColloidBodyPair>& pairs,
                                                     const std::vector<ContactShape>& shapes) const {
  std::vector<ColloidPairForce> out(pairs.size());
  tbb::parallel_for(std::size_t(0), pairs.size(), [&](std::size_t k) {
    const ColloidBodyPair& p = pairs[k];
    const ColloidLaw& l = law(p.materialA, p.materialB);
    if (!l.active()) return;
    const ContactShape& sa = shapes[p.shapeA];
    const ContactShape& sb = shapes[p.shapeB];
    if (sa.sphereRadius > 0 && sb.sphereRadius > 0) {
      out[k] = colloidSpheres(l, p.poseA.position_m, sa.sphereRadius, p.poseB.position_m,
                              sb.sphereRadius);
      return;
    }
    const auto& local = samplers_->local(shapes);
    const PlacedBody a{&sa, p.poseA, local[p.shapeA].get()};
    const PlacedBody b{&sb, p.poseB, local[p.shapeB].get()};
    if (sa.sphereRadius > 0 && p.staticB && !(sb.sphereRadius > 0)) {
      out[k] = colloidSphereSurface(l, p.poseA.position_m, sa.sphereRadius, b, false);
      return;
    }
    if (sb.sphereRadius > 0 && p.staticA && !(sa.sphereRadius > 0)) {
      out[k] = colloidSphereSurface(l, p.poseB.position_m, sb.sphereRadius, a, true);
      return;
    }
    out[k] = colloidSurfaceIntegration(l, a, b, integration_);
  });
  return out;
}

}  // namespace hfdib::dem
