#include "engine/Checkpoint.h"

#include <hdf5.h>

#include <filesystem>

#include <fmt/format.h>

#include "engine/Errors.h"
#include "engine/Output.h"

namespace hfdib {
namespace {

constexpr const char* kFormat = "hfdib-checkpoint";

/// A fixed-length string type of n characters (n >= 1).
hid_t stringType(size_t n) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<size_t>(1, n));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  return t;
}

void writeStringAttribute(hid_t object, const char* name, const std::string& value) {
  hid_t type = stringType(value.size());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

bool readStringAttribute(hid_t object, const char* name, std::string& value) {
  if (H5Aexists(object, name) <= 0) return false;
  hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  hid_t type = H5Aget_type(attr);
  bool ok = H5Tget_class(type) == H5T_STRING;
  if (ok) {
    std::string buffer(H5Tget_size(type), '\0');
    hid_t memType = stringType(buffer.size());
    ok = H5Aread(attr, memType, buffer.data()) >= 0;
    H5Tclose(memType);
    value = buffer.substr(0, buffer.find('\0'));
  }
  H5Tclose(type);
  H5Aclose(attr);
  return ok;
}

}  // namespace

struct CheckpointWriter::File {
  hid_t id = -1;
};

struct CheckpointReader::File {
  hid_t id = -1;
};

CheckpointWriter::CheckpointWriter(const std::string& path, const std::string& kind)
    : file_(std::make_unique<File>()), path_(path), tmp_(path + ".tmp") {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_->id = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_->id < 0) throw IoError(fmt::format("cannot write checkpoint '{}'", tmp_));
  writeStringAttribute(file_->id, "format", kFormat);
  writeStringAttribute(file_->id, "kind", kind);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(file_->id, "version", H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT);
  const int version = kCheckpointVersion;
  H5Awrite(attr, H5T_NATIVE_INT, &version);
  H5Aclose(attr);
  H5Sclose(space);
}

CheckpointWriter::~CheckpointWriter() {
  if (file_->id >= 0) {  // not committed: an error on the way; drop the partial file
    H5Fclose(file_->id);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

namespace {
void writeArray(hid_t file, const std::string& name, hid_t type, const void* data, size_t n,
                const std::string& path) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hsize_t dims[1] = {hsize_t(n)};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, 0);  // no creation time: the same state gives the same bytes
  hid_t set = H5Dcreate2(file, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  herr_t status = set < 0 ? -1 : (n ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0);
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  H5Pclose(lcpl);
  if (status < 0)
    throw IoError(fmt::format("error while writing '{}' into checkpoint '{}'", name, path));
}
}  // namespace

void CheckpointWriter::put(const std::string& name, const std::vector<double>& values) {
  writeArray(file_->id, name, H5T_NATIVE_DOUBLE, values.data(), values.size(), tmp_);
}

void CheckpointWriter::put(const std::string& name, const std::vector<int64_t>& values) {
  writeArray(file_->id, name, H5T_NATIVE_INT64, values.data(), values.size(), tmp_);
}

void CheckpointWriter::putText(const std::string& name, const std::string& text) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t type = stringType(text.size());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, 0);
  hid_t set = H5Dcreate2(file_->id, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  const herr_t status =
      set < 0 ? -1 : H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str());
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  H5Tclose(type);
  H5Pclose(lcpl);
  if (status < 0)
    throw IoError(fmt::format("error while writing '{}' into checkpoint '{}'", name, tmp_));
}

void CheckpointWriter::commit() {
  const bool ok = H5Fflush(file_->id, H5F_SCOPE_GLOBAL) >= 0;
  const bool closed = H5Fclose(file_->id) >= 0;
  file_->id = -1;
  if (!ok || !closed) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw IoError(fmt::format("error while writing checkpoint '{}' (disk full?)", tmp_));
  }
  commitFile(tmp_, path_);
}

CheckpointReader::CheckpointReader(const std::string& path)
    : file_(std::make_unique<File>()), path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::is_regular_file(path))
    throw InputError(fmt::format("checkpoint '{}' does not exist", path));
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(fmt::format("'{}' is not an HFDIB-VDB checkpoint (not an HDF5 file; "
                                 "checkpoints before format {} were raw binary and cannot be read)",
                                 path, kCheckpointVersion));
  file_->id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_->id < 0) throw InputError(fmt::format("cannot open checkpoint '{}'", path));
  std::string format;
  if (!readStringAttribute(file_->id, "format", format) || format != kFormat)
    throw InputError(fmt::format("'{}' is an HDF5 file but not an HFDIB-VDB checkpoint", path));
  readStringAttribute(file_->id, "kind", kind_);
  if (H5Aexists(file_->id, "version") > 0) {
    hid_t attr = H5Aopen(file_->id, "version", H5P_DEFAULT);
    H5Aread(attr, H5T_NATIVE_INT, &version_);
    H5Aclose(attr);
  }
  if (version_ != kCheckpointVersion)
    throw InputError(fmt::format("checkpoint '{}' has format version {} (kind '{}'); this build "
                                 "reads version {} only",
                                 path, version_, kind_, kCheckpointVersion));
}

CheckpointReader::~CheckpointReader() {
  if (file_->id >= 0) H5Fclose(file_->id);
}

void CheckpointReader::expectKind(const std::string& kind) const {
  if (kind_ != kind)
    throw InputError(fmt::format("checkpoint '{}' was written by a '{}' run (format version {}); "
                                 "this case is a '{}' run",
                                 path_, kind_, version_, kind));
}

bool CheckpointReader::has(const std::string& name) const {
  // Each level of the path must exist for H5Lexists to answer without an error.
  size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file_->id, name.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_->id, name.c_str(), H5P_DEFAULT) > 0;
}

namespace {
template <class T>
std::vector<T> readArray(hid_t file, const std::string& name, hid_t type, const std::string& path) {
  hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0)
    throw InputError(fmt::format("checkpoint '{}' lacks '{}' (written by another version or "
                                 "another kind of run?)",
                                 path, name));
  hid_t space = H5Dget_space(set);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> values(n > 0 ? size_t(n) : 0);
  const herr_t status =
      values.empty() ? 0 : H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(set);
  if (status < 0) throw InputError(fmt::format("checkpoint '{}': cannot read '{}'", path, name));
  return values;
}
}  // namespace

std::vector<double> CheckpointReader::reals(const std::string& name) const {
  return readArray<double>(file_->id, name, H5T_NATIVE_DOUBLE, path_);
}

std::vector<int64_t> CheckpointReader::ints(const std::string& name) const {
  return readArray<int64_t>(file_->id, name, H5T_NATIVE_INT64, path_);
}

std::vector<double> CheckpointReader::reals(const std::string& name, size_t size) const {
  std::vector<double> v = reals(name);
  if (v.size() != size)
    throw InputError(fmt::format("checkpoint '{}': '{}' holds {} values where this case has {} "
                                 "(written for another grid or body count)",
                                 path_, name, v.size(), size));
  return v;
}

double CheckpointReader::real(const std::string& name) const {
  const std::vector<double> v = reals(name, 1);
  return v[0];
}

int64_t CheckpointReader::integer(const std::string& name) const {
  const std::vector<int64_t> v = ints(name);
  if (v.size() != 1)
    throw InputError(fmt::format("checkpoint '{}': '{}' is not a single value", path_, name));
  return v[0];
}

std::string CheckpointReader::text(const std::string& name) const {
  hid_t set = H5Dopen2(file_->id, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw InputError(fmt::format("checkpoint '{}' lacks '{}'", path_, name));
  hid_t type = H5Dget_type(set);
  std::string buffer(H5Tget_size(type), '\0');
  hid_t memType = stringType(buffer.size());
  const herr_t status = H5Dread(set, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data());
  H5Tclose(memType);
  H5Tclose(type);
  H5Dclose(set);
  if (status < 0) throw InputError(fmt::format("checkpoint '{}': cannot read '{}'", path_, name));
  return buffer.substr(0, buffer.find('\0'));
}

}  // namespace hfdib
