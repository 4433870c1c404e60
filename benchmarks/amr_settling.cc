// Speed against accuracy of the adaptive grid with a moving body (issue 8): the settling sphere
// of ten Cate et al. (2002) case E4 on uniform and adaptive composite grids, the fine band
// following the sphere (solvers/amr/SettlingSphereCase). One run per command line:
//   bench_amr_settling CPD LEVELS BAND BUFFER [OUT.csv] [TRAJECTORY.csv]
// (HFDIB_SETTLE_CASE = E1..E4 picks another case, default E4; HFDIB_SETTLE_END the end time;
// HFDIB_SETTLE_FORCING = volume (default) or interpolated;
// HFDIB_SETTLE_BOX = "X,Y,Z" (m) another box, the sphere released at its centre line 32.5 mm
// below the lid, as in the experiment)
// prints one table row and appends it to OUT.csv (default amr_settling.csv);
// scripts/plot_amr_settling.py draws docs/amr_settling_speed_accuracy.png from that file and
// docs/settling_runs.csv (the uniform MAC solver). Error reference: the measured u_inf.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "solvers/amr/SettlingSphereCase.h"

using namespace hfdib;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s CPD LEVELS BAND BUFFER [OUT.csv] [TRAJECTORY.csv]\n", argv[0]);
    return 2;
  }
  const char* name = std::getenv("HFDIB_SETTLE_CASE") ? std::getenv("HFDIB_SETTLE_CASE") : "E4";
  SettlingSphereCase c = tenCate2002(name);
  c.cellsPerDiameter = std::atoi(argv[1]);
  c.levels = std::atoi(argv[2]);
  c.bandCells = std::atof(argv[3]);
  c.bufferCells = std::atof(argv[4]);
  if (c.cellsPerDiameter < 1 || c.levels < 1 || !(c.bandCells >= 1) || !(c.bufferCells > 0)) {
    std::fprintf(stderr, "CPD %s, LEVELS %s, BAND %s, BUFFER %s: need CPD >= 1, LEVELS >= 1, "
                         "BAND >= 1, BUFFER > 0\n", argv[1], argv[2], argv[3], argv[4]);
    return 2;
  }
  const std::string out = argc > 5 ? argv[5] : "amr_settling.csv";
  if (argc > 6) c.trajectoryCsv = argv[6];
  if (const char* e = std::getenv("HFDIB_SETTLE_END")) c.endTime = std::atof(e);
  if (const char* e = std::getenv("HFDIB_SETTLE_FORCING")) c.forcing = e;
  if (const char* e = std::getenv("HFDIB_SETTLE_BOX")) {
    if (std::sscanf(e, "%lf,%lf,%lf", &c.box[0], &c.box[1], &c.box[2]) != 3) {
      std::fprintf(stderr, "HFDIB_SETTLE_BOX=%s: expected X,Y,Z in metres\n", e);
      return 2;
    }
    c.release = {0.5 * c.box[0], 0.5 * c.box[1], c.box[2] - 0.0325};
  }
  const SettlingSphereResult r = runSettlingSphere(c);
  const double uRef = c.referenceSpeed;  // the measured u_inf
  std::string per;
  for (size_t k = 0; k < r.leavesPerLevel.size(); ++k) {
    if (k) per += ' ';
    per += std::to_string(r.leavesPerLevel[k]);
  }
  const bool fresh = !std::ifstream(out).good();
  FILE* f = std::fopen(out.c_str(), "a");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 4;
  }
  if (fresh)
    std::fprintf(f, "case,cells_per_diameter,levels,band_cells,buffer_cells,u_max_m_s,rel_error,"
                    "mean_leaves,leaves_per_level,steps,regrids,t_s,setup_s,step_s,regrid_s,"
                    "cpu_s\n");
  std::fprintf(f, "%s,%d,%d,%g,%g,%.6f,%.5f,%.0f,%s,%d,%d,%.4f,%.3f,%.3f,%.3f,%.1f\n",
               name, c.cellsPerDiameter, c.levels, c.bandCells, c.bufferCells, r.maxSpeed,
               r.maxSpeed / uRef - 1, r.meanLeaves, per.c_str(), r.steps, r.regrids, r.time,
               r.setupSeconds, r.stepSeconds, r.regridSeconds, r.cpuSeconds);
  std::fclose(f);
  std::printf("cpd levels band buffer  u_max m/s   error  mean leaves  steps regrids  t s  "
              "step s  regrid s  cpu s\n");
  std::printf("%3d %6d %4g %6g  %.5f  %+6.2f%%  %11.0f %6d %7d %5.3f %7.1f %9.2f %6.1f\n",
              c.cellsPerDiameter, c.levels, c.bandCells, c.bufferCells, r.maxSpeed,
              100 * (r.maxSpeed / uRef - 1), r.meanLeaves, r.steps, r.regrids, r.time,
              r.stepSeconds, r.regridSeconds, r.cpuSeconds);
  std::printf("leaves per level (last grid): %s\n", per.c_str());
  return 0;
}
