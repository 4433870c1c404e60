#pragma once
// Appends validation figures to build/validation/summary.csv
// (header: case,metric,value,reference,tolerance,unit,passed) and prints them.
#include <string>

namespace hfdib::test {

/// Records one figure. passed is decided by the caller (the test asserts it as well).
void recordValidation(const std::string& caseName, const std::string& metric, double value,
                      double reference, double tolerance, const std::string& unit, bool passed);

/// Prints an informational timing figure; it is NOT written to summary.csv (timings belong in
/// benchmarks, docs/BENCHMARKS.md). Same arguments as recordValidation for convenience.
void printTiming(const std::string& caseName, const std::string& metric, double value,
                 double reference, double tolerance, const std::string& unit, bool passed);

/// Folder for validation outputs (plots' data), created on demand: build/validation/<sub>.
std::string validationDir(const std::string& sub = "");

/// Path of a file in ../shared/reference or its copy in tests/data.
std::string referencePath(const std::string& name);

}  // namespace hfdib::test
