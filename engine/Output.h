#pragma once
// Output files: atomic writes, CSV time series, VDB and XDMF/HDF5 snapshots of fields that live on
// a BlockTopology. A file either appears complete or not at all (written to NAME.tmp, renamed).
#include <array>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/Topology.h"

namespace hfdib {

/// Writes text to path atomically (temporary file + rename). Throws IoError.
void writeFileAtomic(const std::string& path, const std::string& content);
/// Renames a finished temporary file onto its final name. Throws IoError.
void commitFile(const std::string& tmpPath, const std::string& path);

/// A file written as path.tmp and renamed onto path by commit(); destroyed uncommitted (an error
/// on the way), the temporary file is removed: a crash or a full disk leaves the previous file
/// whole and nothing half-written.
class PendingFile {
 public:
  explicit PendingFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {}
  ~PendingFile();
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  const std::string& tmp() const { return tmp_; }
  void commit();

 private:
  std::string path_, tmp_;
  bool committed_ = false;
};

/// Appends rows to a CSV file; the header is written when the file is created.
class CsvSeries {
 public:
  CsvSeries() = default;
  /// append: continue an existing file (restart) instead of starting a new one.
  CsvSeries(const std::string& path, const std::vector<std::string>& columns, bool append = false);
  void append(const std::vector<double>& row);
  bool isOpen() const { return out_.is_open(); }

 private:
  std::ofstream out_;
  size_t columns_ = 0;
  std::string path_;
};

/// A cell-centred scalar field on a topology (one value per allocated cell).
struct ScalarFieldRef {
  std::string name;
  const std::vector<double>* values;
};

/// A face-centred (MAC) vector field: component a of cell (i,j,k) sits on its low a-face.
struct StaggeredFieldRef {
  std::string name;
  std::array<const std::vector<double>*, 3> components;
};

/// Writes an OpenVDB file: scalars as FloatGrids, staggered fields as Vec3fGrids with
/// GRID_STAGGERED class, and `fog` (values in [0,1]) as a fog-volume grid named "density", all
/// restricted to the fluid cells, with the world transform of the voxel size. Atomic.
void writeVdb(const std::string& path, const BlockTopology& topo,
              const std::vector<ScalarFieldRef>& scalars,
              const std::vector<StaggeredFieldRef>& staggered, const std::vector<double>* fog);

/// Writes NAME.h5 and NAME.xmf (ParaView/VisIt) over the bounding box of the topology: cell
/// data on a 3DCoRectMesh, non-fluid cells as NaN. Vector fields are given cell-centred.
void writeXdmf(const std::string& basePath, const BlockTopology& topo, double time,
               const std::vector<ScalarFieldRef>& scalars,
               const std::vector<std::pair<std::string, std::array<const std::vector<double>*, 3>>>&
                   vectors);

}  // namespace hfdib
