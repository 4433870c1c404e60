#pragma once
// The checkpoint file of every run kind: one HDF5 file, self-describing and versioned. The root
// carries the attributes `format` ("hfdib-checkpoint"), `version` (kCheckpointVersion) and
// `kind` (the run kind that wrote it: "fluid", "coupled", ...); each part of the state is a
// group of named 1-D datasets ("fluid/u0", "dem/position", "loop/step"), so that `h5dump` shows
// it. Doubles are stored as doubles: a restart continues bit for bit. Knows no physics: the
// solvers name their own datasets.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hfdib {

inline constexpr int kCheckpointVersion = 1;

/// Writes `path` through `path.tmp`, renamed onto `path` by commit() (atomic: a crash leaves the
/// previous file whole). Throws IoError naming the file.
class CheckpointWriter {
 public:
  CheckpointWriter(const std::string& path, const std::string& kind);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  /// name: "group/dataset" (groups are created as needed).
  void put(const std::string& name, const std::vector<double>& values);
  void put(const std::string& name, const std::vector<int64_t>& values);
  void put(const std::string& name, double value) { put(name, std::vector<double>{value}); }
  void putInt(const std::string& name, int64_t value) { put(name, std::vector<int64_t>{value}); }
  void putText(const std::string& name, const std::string& text);
  /// Flushes, closes and renames onto the final path.
  void commit();

 private:
  struct File;
  std::unique_ptr<File> file_;
  std::string path_, tmp_;
};

/// Reads a file written by CheckpointWriter. InputError naming the file when it is not an
/// HDF5 file, not a checkpoint, of another version, or lacks a dataset a reader asks for.
class CheckpointReader {
 public:
  explicit CheckpointReader(const std::string& path);
  ~CheckpointReader();
  CheckpointReader(const CheckpointReader&) = delete;
  CheckpointReader& operator=(const CheckpointReader&) = delete;

  const std::string& path() const { return path_; }
  const std::string& kind() const { return kind_; }
  int version() const { return version_; }
  /// InputError unless the file was written by a run of this kind.
  void expectKind(const std::string& kind) const;

  bool has(const std::string& name) const;
  std::vector<double> reals(const std::string& name) const;
  std::vector<int64_t> ints(const std::string& name) const;
  double real(const std::string& name) const;
  int64_t integer(const std::string& name) const;
  std::string text(const std::string& name) const;
  /// reals(name), InputError unless it holds exactly `size` values (a state of another grid).
  std::vector<double> reals(const std::string& name, size_t size) const;

 private:
  struct File;
  std::unique_ptr<File> file_;
  std::string path_, kind_;
  int version_ = 0;
};

}  // namespace hfdib
