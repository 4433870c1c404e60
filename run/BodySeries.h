#pragma once
// bodies.csv of a coupled run (uniform or adaptive grid): one row per body per output step,
// with its pose, velocities, hydrodynamic and contact loads.
#include <string>
#include <vector>

#include "engine/Output.h"
#include "solvers/coupling/ImmersedBoundary.h"
#include "solvers/dem/DemSystem.h"

namespace hfdib::detail {

class BodySeries {
 public:
  /// append: continue an existing file (restart).
  explicit BodySeries(const std::string& path, bool append = false);
  /// loads[i]: body i's hydrodynamic load (zero where loads is shorter).
  void append(double time, const dem::DemSystem& dem,
              const std::vector<coupling::HydroLoad>& loads);

 private:
  CsvSeries csv_;
};

}  // namespace hfdib::detail
