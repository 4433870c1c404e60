// CompositeBodies::save / restore: what one coupled step on the adaptive grid hands the next
// (each body's forced leaves and centre, the momentum inside it, the owners of the carried
// sources, the poses at the last regrid and the virtual mass's accelerations).
#include <fmt/format.h>

#include <algorithm>

#include "engine/Errors.h"
#include "solvers/amr/CompositeBodies.h"

namespace hfdib {
namespace {
void put3(std::vector<double>& out, const Vec3d& v) { out.insert(out.end(), {v[0], v[1], v[2]}); }
Vec3d get3(const std::vector<double>& in, size_t& k) {
  const Vec3d v{in[k], in[k + 1], in[k + 2]};
  k += 3;
  return v;
}
constexpr size_t kLeafValues = 14;  // weight, target (3), probe, phi, normal (3), surface (3), lambda, phi
}  // namespace

void CompositeBodies::save(CheckpointWriter& out, const std::string& g) const {
  out.putInt(g + "/started", started_ ? 1 : 0);
  std::vector<double> inside, centres, regrid, leafValues;
  for (const Inside& in : inside_) {
    put3(inside, in.p);
    put3(inside, in.l);
  }
  for (const Vec3d& c : forcingCentre_) put3(centres, c);
  for (size_t b = 0; b < regridPosition_.size(); ++b) {
    const dem::Quat& q = regridOrientation_[b];
    regrid.insert(regrid.end(), {regridPosition_[b].x(), regridPosition_[b].y(),
                                 regridPosition_[b].z(), q.w(), q.x(), q.y(), q.z()});
  }
  std::vector<int64_t> counts, leafIds;
  for (const BodyLeaves& bl : leaves_) {
    counts.push_back(int64_t(bl.forced.size()));
    for (size_t k = 0; k < bl.forced.size(); ++k) {
      const ForcedLeaf& f = bl.forced[k];
      leafIds.push_back(f.leaf);
      leafValues.push_back(f.weight);
      put3(leafValues, f.target);
      leafValues.insert(leafValues.end(), {f.probe ? 1.0 : 0.0, f.phi});
      put3(leafValues, f.normal);
      put3(leafValues, f.surface);
      leafValues.push_back(k < bl.lambda.size() ? bl.lambda[k] : 0.0);
      leafValues.push_back(k < bl.phi.size() ? bl.phi[k] : 0.0);
    }
  }
  std::vector<std::pair<int64_t, int>> owners(lastOwner_.begin(), lastOwner_.end());
  std::sort(owners.begin(), owners.end());
  std::vector<int64_t> ownerLeaves, ownerBodies;
  for (const auto& [leaf, body] : owners) {
    ownerLeaves.push_back(leaf);
    ownerBodies.push_back(body);
  }
  out.put(g + "/inside_momentum", inside);
  out.put(g + "/forcing_centre", centres);
  out.put(g + "/regrid_poses", regrid);
  out.put(g + "/leaf_counts", counts);
  out.put(g + "/leaf_ids", leafIds);
  out.put(g + "/leaf_values", leafValues);
  out.put(g + "/owner_leaves", ownerLeaves);
  out.put(g + "/owner_bodies", ownerBodies);
  vm_.save(out, g + "/virtual_mass");
}

void CompositeBodies::restore(const CheckpointReader& in, const std::string& g) {
  started_ = in.integer(g + "/started") != 0;
  const std::vector<double> inside = in.reals(g + "/inside_momentum");
  const std::vector<double> centres = in.reals(g + "/forcing_centre");
  const std::vector<double> regrid = in.reals(g + "/regrid_poses");
  const std::vector<int64_t> counts = in.ints(g + "/leaf_counts");
  const std::vector<int64_t> leafIds = in.ints(g + "/leaf_ids");
  const std::vector<double> leafValues = in.reals(g + "/leaf_values", kLeafValues * leafIds.size());
  size_t total = 0;
  for (int64_t c : counts) total += size_t(c);
  if (inside.size() % 6 || centres.size() % 3 || regrid.size() % 7 || total != leafIds.size())
    throw InputError(fmt::format("checkpoint '{}': '{}' is corrupt", in.path(), g));
  inside_.resize(inside.size() / 6);
  size_t k = 0;
  for (Inside& v : inside_) {
    v.p = get3(inside, k);
    v.l = get3(inside, k);
  }
  forcingCentre_.resize(centres.size() / 3);
  k = 0;
  for (Vec3d& c : forcingCentre_) c = get3(centres, k);
  regridPosition_.clear();
  regridOrientation_.clear();
  for (size_t i = 0; i + 7 <= regrid.size(); i += 7) {
    regridPosition_.emplace_back(regrid[i], regrid[i + 1], regrid[i + 2]);
    regridOrientation_.emplace_back(regrid[i + 3], regrid[i + 4], regrid[i + 5], regrid[i + 6]);
  }
  leaves_.assign(counts.size(), {});
  size_t n = 0;
  k = 0;
  for (size_t b = 0; b < counts.size(); ++b)
    for (int64_t i = 0; i < counts[b]; ++i, ++n) {
      ForcedLeaf f;
      f.leaf = leafIds[n];
      f.weight = leafValues[k++];
      f.target = get3(leafValues, k);
      f.probe = leafValues[k++] != 0;
      f.phi = leafValues[k++];
      f.normal = get3(leafValues, k);
      f.surface = get3(leafValues, k);
      leaves_[b].forced.push_back(f);
      leaves_[b].lambda.push_back(leafValues[k++]);
      leaves_[b].phi.push_back(leafValues[k++]);
    }
  const std::vector<int64_t> ownerLeaves = in.ints(g + "/owner_leaves");
  const std::vector<int64_t> ownerBodies = in.ints(g + "/owner_bodies");
  if (ownerLeaves.size() != ownerBodies.size())
    throw InputError(fmt::format("checkpoint '{}': '{}/owner_*' are corrupt", in.path(), g));
  lastOwner_.clear();
  for (size_t i = 0; i < ownerLeaves.size(); ++i) lastOwner_[ownerLeaves[i]] = int(ownerBodies[i]);
  vm_.restore(in, g + "/virtual_mass");
}

}  // namespace hfdib
