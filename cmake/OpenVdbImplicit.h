// Forced into every translation unit of the clang builds (sanitizers, fuzzers): OpenVDB's headers
// declare `extern template` instantiations that Debian's gcc-built libopenvdb provides under
// gcc's mangling of their signatures (nested typedefs such as Tree::ValueConverter<bool>::Type),
// which clang mangles differently: links fail on e.g. tools::extractActiveVoxelSegmentMasks.
// Without the macro each translation unit instantiates what it uses.
#pragma once
#include <openvdb/version.h>
#undef OPENVDB_USE_EXPLICIT_INSTANTIATION
