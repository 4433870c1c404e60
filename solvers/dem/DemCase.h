#pragma once
// Dry granular runs (case.solver = "dem", no fluid): the dem.* keys and the [material.NAME],
// [shape.NAME], [wall.NAME], [body.NAME] and [pour.NAME] tables of a case file, a DemSystem built
// from them (every reference, size, mass and initial overlap checked before anything is written),
// and the run loop with its outputs. Keys by example: docs/DEM_CASES.md.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/Parameters.h"
#include "engine/RunControl.h"
#include "geometry/Shapes.h"
#include "solvers/dem/DemSystem.h"

namespace hfdib::dem {

/// Declares dem.*, output.scene_vdb and the groups material, shape, wall, body, pour.
void declareDemParameters(ParameterSet& params);

/// One body as built from the case: its table name ("body.ball", "pour.grains[17]").
struct DemBodyInfo {
  std::string name;
  std::string shape, material;
  std::string where;  ///< "case.toml:31" where its table or position was given
  /// A fixed body the fluid box cuts (a filter wall): it may reach through no-slip box faces.
  bool cutByBox = false;
};

/// The level-set resolution of a shape, given its smallest dimension (m). Coupled runs set it
/// (coupling::couplingResolution at the fluid cell size); a dry DEM leaves it empty, and the
/// shape's voxels_across key with the DEM's band is used. vdb shapes keep their voxels.
using ShapeResolution = std::function<LevelSetResolution(double smallestDimension)>;

class DemCase {
 public:
  /// Builds and checks the system. caseDir: folder that relative file paths start from. Throws
  /// InputError (naming the table, key, value and what is allowed) for missing shapes or
  /// materials, bad sizes, non-positive masses, pours that do not fit, initial overlaps above
  /// dem.overlap_tolerance and an explicit dem.time_step above the stable step.
  /// shapeResolution: set for a coupled run (the shapes' voxels_across is then not used).
  DemCase(const ParameterSet& params, const std::string& caseDir,
          ShapeResolution shapeResolution = {});
  ~DemCase();

  DemSystem& system() { return *system_; }
  const DemSystem& system() const { return *system_; }
  const std::vector<DemBodyInfo>& bodies() const { return info_; }
  /// The DEM step of a dry run, s.
  double timeStep() const { return dt_; }
  /// The stable step: shortest contact duration / dem.steps_per_contact, s (1e300: no contacts).
  double stableTimeStep() const { return stable_; }
  bool automaticStep() const { return automatic_; }
  /// Logs bodies, shapes, walls and the step.
  void logSetup() const;
  /// body_names.csv in outputDir: id, table name, shape, material, kind (free/fixed/prescribed).
  void writeBodyNames(const std::string& outputDir) const;

  /// Free bodies at rest placed by a driver after the case was built (the rheometer's seeding;
  /// a coupled case may be built without bodies): of [shape.SHAPE] and [material.MATERIAL],
  /// named NAME[i] in body_names.csv and messages, `where` ("case.toml:12: ") in front of them.
  /// Not checked for overlaps (the caller places them apart). The stable DEM step is computed
  /// again (the DemSystem finalizes itself again at its next step). Throws InputError for an
  /// unknown shape or material, or a dem.time_step above the new stable step.
  void addBodies(const std::string& shape, const std::string& material,
                 const std::vector<std::pair<Vec3, Quat>>& poses, const std::string& name,
                 const std::string& where = "");

  /// A shape built by a driver (washcoating's particle size classes, its wall), named `name`
  /// for addBody / addBodies; returns its index.
  int addShape(const std::string& name, ContactShape shape);
  /// One body of a driver's shape, named exactly `name` (no index appended); returns its index.
  /// Not checked for overlaps. The stable step is computed again.
  int addBody(const std::string& shape, const std::string& material, const Vec3& position,
              const Quat& orientation, BodyKind kind, const std::string& name);
  /// Marks body i as cut by the fluid box (DemBodyInfo::cutByBox).
  void setCutByBox(size_t i) { info_.at(i).cutByBox = true; }
  /// The index of [material.NAME]; InputError naming the known ones if there is none.
  int materialIndex(const std::string& name) const;
  /// DemSystem::removeBodies, keeping the names in step; returns new index per old one (-1).
  std::vector<int> removeBodies(const std::vector<char>& remove);

  /// bodies_NNNNN.csv (pose and velocities of every body) and, with output.scene_vdb,
  /// scene_NNNNN.vdb in dir. The run itself is run/DemRun.cc.
  void writeSnapshot(const std::string& dir, int index) const;
  /// dem.reference_speed, m/s: the speed the contacts' step was chosen for.
  double referenceSpeed() const { return referenceSpeed_; }

 private:
  struct Builder;
  friend struct Builder;
  /// stable_ and dt_ from the bodies present (after addBodies).
  void updateTimeStep();

  std::unique_ptr<DemSystem> system_;
  std::vector<DemBodyInfo> info_;
  std::vector<std::string> shapeNames_, materialNames_, wallNames_;
  LevelSet sceneWall_;  // a level-set wall for the scene files (first one at the origin)
  double dt_ = 0, stable_ = 0, referenceSpeed_ = 1;
  double dtMax_ = 1e300, idleStep_ = 1;  ///< time.dt_max; the step without contact partners
  bool automatic_ = true, writeScene_ = false, coupled_ = false;
  std::string law_;
};

}  // namespace hfdib::dem
