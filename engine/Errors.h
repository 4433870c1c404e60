#pragma once
// Typed errors of HFDIB-VDB. Library code throws; the one catch is in apps/hfdib/main.cc.
#include <stdexcept>
#include <string>

namespace hfdib {

/// Bad user input: case file, key, value or command line. Exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The simulation became invalid (NaN/Inf, solver divergence). Exit code 3.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// File could not be read or written. Exit code 4.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hfdib
