#include "engine/Output.h"

#include <fmt/format.h>

#include <filesystem>
#include <iomanip>
#include <limits>

#include "engine/Errors.h"

namespace hfdib {

void commitFile(const std::string& tmpPath, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmpPath, path, ec);
  if (ec) throw IoError(fmt::format("cannot rename '{}' to '{}': {}", tmpPath, path, ec.message()));
}

PendingFile::~PendingFile() {
  if (committed_) return;
  std::error_code ec;  // an error on the way: nothing half-written stays behind
  std::filesystem::remove(tmp_, ec);
}

void PendingFile::commit() {
  commitFile(tmp_, path_);
  committed_ = true;
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  PendingFile file(path);
  {
    std::ofstream out(file.tmp(), std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(fmt::format("cannot write '{}'", path));
    out << content;
    out.flush();
    if (!out) throw IoError(fmt::format("error while writing '{}' (disk full?)", path));
  }
  file.commit();
}

CsvSeries::CsvSeries(const std::string& path, const std::vector<std::string>& columns,
                     bool append)
    : columns_(columns.size()), path_(path) {
  const bool continuing = append && std::filesystem::exists(path);
  out_.open(path, continuing ? std::ios::app : std::ios::trunc);
  if (!out_) throw IoError(fmt::format("cannot write '{}'", path));
  if (!continuing) {
    for (size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
    out_ << '\n';
  }
  out_ << std::setprecision(std::numeric_limits<double>::max_digits10);
}

void CsvSeries::append(const std::vector<double>& row) {
  for (size_t i = 0; i < row.size(); ++i) out_ << (i ? "," : "") << row[i];
  out_ << '\n';
  out_.flush();
  if (!out_) throw IoError(fmt::format("error while writing '{}' (disk full?)", path_));
}

}  // namespace hfdib
