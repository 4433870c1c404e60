// DemSystem::save / restore: the state a DEM run continues from bit for bit (the bodies, the
// time, the forces of the last evaluation that the next half-kick uses, and the contacts'
// tangential springs).
#include <fmt/format.h>

#include "engine/Errors.h"
#include "solvers/dem/DemSystemImpl.h"

namespace hfdib::dem {
namespace {

void append(std::vector<double>& out, const Vec3& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); }
Vec3 vec3(const std::vector<double>& in, size_t& k) {
  const Vec3 v(in[k], in[k + 1], in[k + 2]);
  k += 3;
  return v;
}

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) append(out, x);
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& in) {
  std::vector<Vec3> out(in.size() / 3);
  size_t k = 0;
  for (Vec3& x : out) x = vec3(in, k);
  return out;
}

constexpr size_t kStateValues = 13;    // position, orientation (w x y z), velocity, L
constexpr size_t kHistoryValues = 16;  // point, xi, rolling, lens radius, overlap, normal, age

}  // namespace

void DemSystem::save(CheckpointWriter& out, const std::string& g) const {
  out.put(g + "/time", time_);
  out.put(g + "/elastic_energy", elastic_);
  std::vector<double> state;
  state.reserve(kStateValues * bodies_.size());
  for (const RigidBody& b : bodies_) {
    const BodyState& s = b.state;
    append(state, s.position);
    state.insert(state.end(), {s.orientation.w(), s.orientation.x(), s.orientation.y(),
                               s.orientation.z()});
    append(state, s.velocity);
    append(state, s.angularMomentum);
  }
  out.put(g + "/bodies", state);
  out.put(g + "/contact_force", flatten(force_));
  out.put(g + "/contact_torque", flatten(torque_));
  out.put(g + "/wall_force", flatten(wallForce_));
  out.put(g + "/mean_wall_force", flatten(meanWallForce_));
  std::vector<double> moments;
  for (const Mat3& m : contactMoment_)
    for (int i = 0; i < 9; ++i) moments.push_back(m.data()[i]);
  out.put(g + "/contact_moment", moments);
  std::vector<int64_t> keys, counts;
  std::vector<double> springs;
  for (const auto& [key, entries] : impl_->history) {
    keys.push_back(int64_t(key));
    counts.push_back(int64_t(entries.size()));
    for (const HistoryEntry& e : entries) {
      append(springs, e.point);
      append(springs, e.xi);
      append(springs, e.rolling);
      springs.insert(springs.end(), {e.lensRadius, e.lensOverlap});
      append(springs, e.lensNormal);
      springs.push_back(double(e.lensAge));
    }
  }
  out.put(g + "/history_keys", keys);
  out.put(g + "/history_counts", counts);
  out.put(g + "/history", springs);
}

void DemSystem::restore(const CheckpointReader& in, const std::string& g) {
  if (!finalized_) finalize();  // the laws and samplers; its forces are replaced below
  const std::vector<double> state = in.reals(g + "/bodies");
  if (state.size() != kStateValues * bodies_.size())
    throw InputError(fmt::format("checkpoint '{}' holds {} bodies; this case has {}", in.path(),
                                 state.size() / kStateValues, bodies_.size()));
  time_ = in.real(g + "/time");
  elastic_ = in.real(g + "/elastic_energy");
  size_t k = 0;
  for (RigidBody& b : bodies_) {
    BodyState& s = b.state;
    s.position = vec3(state, k);
    s.orientation = Quat(state[k], state[k + 1], state[k + 2], state[k + 3]);
    k += 4;
    s.velocity = vec3(state, k);
    s.angularMomentum = vec3(state, k);
  }
  force_ = unflatten(in.reals(g + "/contact_force", 3 * bodies_.size()));
  torque_ = unflatten(in.reals(g + "/contact_torque", 3 * bodies_.size()));
  wallForce_ = unflatten(in.reals(g + "/wall_force"));
  meanWallForce_ = unflatten(in.reals(g + "/mean_wall_force"));
  const std::vector<double> moments = in.reals(g + "/contact_moment");
  contactMoment_.assign(moments.size() / 9, Mat3::Zero());
  for (size_t m = 0; m < contactMoment_.size(); ++m)
    for (int i = 0; i < 9; ++i) contactMoment_[m].data()[i] = moments[9 * m + i];
  const std::vector<int64_t> keys = in.ints(g + "/history_keys");
  const std::vector<int64_t> counts = in.ints(g + "/history_counts");
  const std::vector<double> springs = in.reals(g + "/history");
  size_t total = 0;
  for (int64_t c : counts) total += size_t(c);
  if (counts.size() != keys.size() || springs.size() != kHistoryValues * total)
    throw InputError(fmt::format("checkpoint '{}': the contact history is corrupt", in.path()));
  impl_->history.clear();
  k = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    std::vector<HistoryEntry>& entries = impl_->history[uint64_t(keys[i])];
    for (int64_t n = 0; n < counts[i]; ++n) {
      HistoryEntry e;
      e.point = vec3(springs, k);
      e.xi = vec3(springs, k);
      e.rolling = vec3(springs, k);
      e.lensRadius = springs[k++];
      e.lensOverlap = springs[k++];
      e.lensNormal = vec3(springs, k);
      e.lensAge = int(springs[k++]);
      entries.push_back(e);
    }
  }
  // The Verlet lists were built at the initial poses: rebuilt at the first step.
  impl_->contactPairs.clear();
  impl_->lubricationPairs.clear();
  impl_->colloidPairs.clear();
}

}  // namespace hfdib::dem
