#pragma once
// Raw binary I/O of the checkpoints (solvers/fluid/FluidSolver.cc, solvers/amr/AdaptiveCheckpoint.cc):
// plain values and arrays of doubles in the machine's byte order. A checkpoint is read back by
// the same build on the same machine; the callers check the stream and the sizes.
#include <cstddef>
#include <istream>
#include <ostream>
#include <vector>

namespace hfdib::binary {

template <typename T>
void writePod(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void readPod(std::istream& in, T& v) {
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
}
/// The values only (the reader knows the size).
inline void writeArray(std::ostream& out, const std::vector<double>& v) {
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
}
/// Fills v, already of the right size.
inline void readArray(std::istream& in, std::vector<double>& v) {
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(double)));
}

}  // namespace hfdib::binary
