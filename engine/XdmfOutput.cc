// XDMF + HDF5 export for ParaView (dense over the box; non-fluid cells are NaN).
#include <fmt/format.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "engine/Errors.h"
#include "engine/Output.h"

namespace hfdib {
namespace {

void writeDataset(hid_t file, const std::string& name, const std::array<int, 3>& n,
                  const std::vector<float>& data, int components, const std::string& path) {
  hsize_t dims[4] = {hsize_t(n[2]), hsize_t(n[1]), hsize_t(n[0]), hsize_t(components)};
  hid_t space = H5Screate_simple(components > 1 ? 4 : 3, dims, nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, 0);  // no creation time: the same state gives the same bytes
  hid_t set = H5Dcreate2(file, name.c_str(), H5T_NATIVE_FLOAT, space, H5P_DEFAULT, dcpl,
                         H5P_DEFAULT);
  H5Pclose(dcpl);
  herr_t status =
      set < 0 ? -1 : H5Dwrite(set, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (status < 0)
    throw IoError(fmt::format("cannot write dataset '{}' into '{}' (disk full?)", name, path));
}

}  // namespace

void writeXdmf(const std::string& basePath, const BlockTopology& topo, double time,
               const std::vector<ScalarFieldRef>& scalars,
               const std::vector<std::pair<std::string, std::array<const std::vector<double>*, 3>>>&
                   vectors) {
  const auto n = topo.cells();
  const size_t cells = size_t(n[0]) * n[1] * n[2];
  const std::string h5 = basePath + ".h5";
  PendingFile pending(h5);
  const std::string h5name = std::filesystem::path(h5).filename().string();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fcreate(pending.tmp().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw IoError(fmt::format("cannot create HDF5 file '{}' (disk full?)", h5));
  struct Closer {  // closes the file on every way out
    hid_t& id;
    ~Closer() {
      if (id >= 0) H5Fclose(id);
    }
  } closer{file};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto gather = [&](const std::vector<double>& v, std::vector<float>& out, int comps, int comp) {
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const int64_t c = topo.cellIndex(i, j, k);
          const size_t dst = ((size_t(k) * n[1] + j) * n[0] + i) * comps + comp;
          out[dst] = topo.isFluid(c) ? float(v[c]) : nan;
        }
  };
  std::string attrs;
  const std::string dimText = fmt::format("{} {} {}", n[2], n[1], n[0]);
  for (const auto& s : scalars) {
    std::vector<float> buf(cells);
    gather(*s.values, buf, 1, 0);
    writeDataset(file, s.name, n, buf, 1, h5);
    attrs += fmt::format(
        "      <Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        "        <DataItem Dimensions=\"{1}\" NumberType=\"Float\" Precision=\"4\" "
        "Format=\"HDF\">{2}:/{0}</DataItem>\n      </Attribute>\n",
        s.name, dimText, h5name);
  }
  for (const auto& [name, comps] : vectors) {
    std::vector<float> buf(cells * 3);
    for (int a = 0; a < 3; ++a) gather(*comps[a], buf, 3, a);
    writeDataset(file, name, n, buf, 3, h5);
    attrs += fmt::format(
        "      <Attribute Name=\"{0}\" AttributeType=\"Vector\" Center=\"Cell\">\n"
        "        <DataItem Dimensions=\"{1} 3\" NumberType=\"Float\" Precision=\"4\" "
        "Format=\"HDF\">{2}:/{0}</DataItem>\n      </Attribute>\n",
        name, dimText, h5name);
  }
  const herr_t closed = H5Fclose(file);
  file = -1;
  if (closed < 0) throw IoError(fmt::format("error while writing '{}' (disk full?)", h5));
  pending.commit();
  const double h = topo.voxelSize();
  const std::string xmf = fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      "    <Grid Name=\"fluid\" GridType=\"Uniform\">\n      <Time Value=\"{}\"/>\n"
      "      <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n"
      "      <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      "        <DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">0 0 0</DataItem>\n"
      "        <DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">{} {} {}</DataItem>\n"
      "      </Geometry>\n{}    </Grid>\n  </Domain>\n</Xdmf>\n",
      time, n[2] + 1, n[1] + 1, n[0] + 1, h, h, h, attrs);
  writeFileAtomic(basePath + ".xmf", xmf);
}

}  // namespace hfdib
