#pragma once
// Writing an OpenVDB file atomically (NAME.tmp, then renamed), for every VDB writer of the
// project: field snapshots (VdbOutput.cc, AmrOutput.cc) and render scenes (geometry/SceneWriter).
#include <openvdb/openvdb.h>

#include <string>

namespace hfdib {

/// Writes grids (and file metadata) to path; throws IoError naming `what` and the path.
void writeVdbFileAtomic(const std::string& path, const openvdb::GridPtrVec& grids,
                        const openvdb::MetaMap& meta = openvdb::MetaMap(),
                        const std::string& what = "VDB file");

}  // namespace hfdib
