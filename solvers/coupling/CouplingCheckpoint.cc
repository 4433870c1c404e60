// The coupling's share of a checkpoint: what one step hands the next (the carried-over forcing
// of each body, the momentum inside it, the virtual mass's accelerations). The fluid and the DEM
// save their own parts (FluidSolver::save, DemSystem::save).
#include <fmt/format.h>

#include "engine/Errors.h"
#include "solvers/coupling/CoupledSystem.h"

namespace hfdib::coupling {

void ImmersedBoundary::save(CheckpointWriter& out, const std::string& g) const {
  out.putInt(g + "/have_previous", havePrevious_ ? 1 : 0);
  out.putInt(g + "/bodies", int64_t(covers_.size()));
  std::vector<double> inside;
  for (const auto& m : insideMomentum_) inside.insert(inside.end(), m.begin(), m.end());
  out.put(g + "/inside_momentum", inside);
  std::vector<int64_t> faces, counts;
  std::vector<double> values;
  for (const auto& body : sources_)
    for (int a = 0; a < 3; ++a) {
      counts.push_back(int64_t(body[a].size()));
      for (const SourceFace& f : body[a]) {
        faces.push_back(f.face);
        values.insert(values.end(), {f.value, f.r[0], f.r[1], f.r[2]});
      }
    }
  out.put(g + "/source_counts", counts);
  out.put(g + "/source_faces", faces);
  out.put(g + "/source_values", values);
}

void ImmersedBoundary::restore(const CheckpointReader& in, const std::string& g) {
  const size_t bodies = size_t(in.integer(g + "/bodies"));
  havePrevious_ = in.integer(g + "/have_previous") != 0;
  // project() keeps the carried sources while the body count stays.
  covers_.assign(bodies, BodyCover{});
  const std::vector<double> inside = in.reals(g + "/inside_momentum");
  if (inside.size() % 6)
    throw InputError(fmt::format("checkpoint '{}': '{}/inside_momentum' is corrupt", in.path(), g));
  insideMomentum_.assign(inside.size() / 6, {});
  for (size_t b = 0; b < insideMomentum_.size(); ++b)
    for (int k = 0; k < 6; ++k) insideMomentum_[b][k] = inside[6 * b + k];
  const std::vector<int64_t> counts = in.ints(g + "/source_counts");
  const std::vector<int64_t> faces = in.ints(g + "/source_faces");
  const std::vector<double> values = in.reals(g + "/source_values", 4 * faces.size());
  if (counts.size() % 3)
    throw InputError(fmt::format("checkpoint '{}': '{}/source_counts' is corrupt", in.path(), g));
  sources_.assign(counts.size() / 3, {});
  size_t k = 0;
  for (size_t b = 0; b < sources_.size(); ++b)
    for (int a = 0; a < 3; ++a)
      for (int64_t n = 0; n < counts[3 * b + a]; ++n, ++k) {
        if (k >= faces.size())
          throw InputError(fmt::format("checkpoint '{}': the carried forcing is corrupt", in.path()));
        SourceFace f;
        f.face = faces[k];
        f.value = values[4 * k];
        for (int i = 0; i < 3; ++i) f.r[i] = float(values[4 * k + 1 + i]);
        sources_[b][a].push_back(f);
      }
  sourceLoads_.clear();
}

void VirtualMass::save(CheckpointWriter& out, const std::string& g) const {
  std::vector<double> a, alpha;
  for (const Vec3& v : acceleration_) a.insert(a.end(), {v.x(), v.y(), v.z()});
  for (const Vec3& v : angularAcceleration_) alpha.insert(alpha.end(), {v.x(), v.y(), v.z()});
  out.put(g + "/acceleration", a);
  out.put(g + "/angular_acceleration", alpha);
}

void VirtualMass::restore(const CheckpointReader& in, const std::string& g) {
  auto read = [&](const std::string& name) {
    const std::vector<double> v = in.reals(g + "/" + name);
    std::vector<Vec3> out(v.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    return out;
  };
  acceleration_ = read("acceleration");
  angularAcceleration_ = read("angular_acceleration");
}

void CoupledSystem::save(CheckpointWriter& out, const std::string& g) const {
  ib_.save(out, g + "/forcing");
  virtualMass_.save(out, g + "/virtual_mass");
}

void CoupledSystem::restore(const CheckpointReader& in, const std::string& g) {
  ib_.restore(in, g + "/forcing");
  virtualMass_.restore(in, g + "/virtual_mass");
}

}  // namespace hfdib::coupling
