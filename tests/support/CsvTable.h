#pragma once
// A numeric CSV file with a header line (bodies.csv, rheology.csv, series.csv), for tests that
// read a run's output: columns by name, rows as doubles (non-numeric cells read as 0).
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hfdib::test {

struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  /// Index of column `name`; throws std::runtime_error if absent.
  size_t column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::runtime_error("CSV column '" + name + "' not found");
    return static_cast<size_t>(it - names.begin());
  }
  /// The values of column `name` over the rows that have it.
  std::vector<double> values(const std::string& name) const {
    const size_t c = column(name);
    std::vector<double> out;
    for (const auto& r : rows)
      if (r.size() > c) out.push_back(r[c]);
    return out;
  }
};

inline std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  for (size_t at = 0, next; at <= line.size(); at = next + 1) {
    next = std::min(line.find(',', at), line.size());
    cells.push_back(line.substr(at, next - at));
  }
  return cells;
}

/// Reads `path`, skipping lines that start with '#' (a reference table's source notes); throws
/// std::runtime_error if it cannot be opened.
inline CsvTable readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  CsvTable t;
  std::string line;
  while (std::getline(in, line) && line.starts_with('#')) {
  }
  t.names = splitCsvLine(line);
  while (std::getline(in, line)) {
    if (line.starts_with('#')) continue;
    std::vector<double> row;
    for (const std::string& cell : splitCsvLine(line)) row.push_back(std::atof(cell.c_str()));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace hfdib::test
