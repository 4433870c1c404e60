#include "tests/support/ValidationSummary.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#ifndef HFDIB_VALIDATION_DIR
#error "HFDIB_VALIDATION_DIR must be defined"
#endif
#ifndef HFDIB_SOURCE_DIR
#error "HFDIB_SOURCE_DIR must be defined"
#endif

namespace hfdib::test {

std::string validationDir(const std::string& sub) {
  std::string dir = HFDIB_VALIDATION_DIR;
  if (!sub.empty()) dir += "/" + sub;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string referencePath(const std::string& name) {
  const std::string local = std::string(HFDIB_SOURCE_DIR) + "/tests/data/" + name;
  if (std::filesystem::exists(local)) return local;
  return std::string(HFDIB_SOURCE_DIR) + "/../shared/reference/" + name;
}

void printTiming(const std::string& caseName, const std::string& metric, double value, double,
                 double, const std::string& unit, bool) {
  fmt::print("[timing, informational] {} {} = {:.4g} {}\n", caseName, metric, value, unit);
}

void recordValidation(const std::string& caseName, const std::string& metric, double value,
                      double reference, double tolerance, const std::string& unit, bool passed) {
  const std::string path = validationDir() + "/summary.csv";
  const std::string row = fmt::format("{},{},{:.8g},{:.8g},{:.8g},{},{}\n", caseName, metric, value,
                                      reference, tolerance, unit, passed ? "true" : "false");
  fmt::print("[validation] {} {} = {:.6g} (reference {:.6g}, tolerance {:.3g} {}) {}\n", caseName,
             metric, value, reference, tolerance, unit, passed ? "PASS" : "FAIL");
  // CTest runs tests in parallel: serialise appends with an exclusive lock.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return;
  ::flock(fd, LOCK_EX);
  if (::lseek(fd, 0, SEEK_END) == 0) {
    const std::string header = "case,metric,value,reference,tolerance,unit,passed\n";
    (void)!::write(fd, header.data(), header.size());
  }
  (void)!::write(fd, row.data(), row.size());
  ::flock(fd, LOCK_UN);
  ::close(fd);
}

}  // namespace hfdib::test
