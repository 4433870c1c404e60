#include "run/BodySeries.h"

namespace hfdib::detail {

BodySeries::BodySeries(const std::string& path, bool append)
    : csv_(path, {"time", "id", "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx",
                  "wy", "wz", "hydro_fx", "hydro_fy", "hydro_fz", "hydro_tx", "hydro_ty",
                  "hydro_tz", "contact_fx", "contact_fy", "contact_fz", "contact_tx", "contact_ty",
                  "contact_tz"},
           append) {}

void BodySeries::append(double time, const dem::DemSystem& dem,
                        const std::vector<coupling::HydroLoad>& loads) {
  for (size_t i = 0; i < dem.bodies().size(); ++i) {
    const dem::RigidBody& b = dem.bodies()[i];
    const dem::Quat& q = b.state.orientation;
    const coupling::HydroLoad load = i < loads.size() ? loads[i] : coupling::HydroLoad{};
    std::vector<double> row{time, double(i)};
    auto put = [&row](const Vec3& v) { row.insert(row.end(), {v.x(), v.y(), v.z()}); };
    put(b.state.position);
    row.insert(row.end(), {q.w(), q.x(), q.y(), q.z()});
    put(b.state.velocity);
    put(b.angularVelocity());
    put(load.force);
    put(load.torque);
    put(dem.contactForces()[i]);
    put(dem.contactTorques()[i]);
    csv_.append(row);
  }
}

}  // namespace hfdib::detail
