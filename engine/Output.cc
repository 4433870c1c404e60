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

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(fmt::format("cannot write '{}'", tmp));
    out << content;
    out.flush();
    if (!out) throw IoError(fmt::format("error while writing '{}'", tmp));
  }
  commitFile(tmp, path);
}

CsvSeries::CsvSeries(const std::string& path, const std::vector<std::string>& columns,
                     bool append)
    : columns_(columns.size()) {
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
}

}  // namespace hfdib
