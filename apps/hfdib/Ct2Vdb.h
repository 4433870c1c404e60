#pragma once
// `hfdib ct2vdb`: a CT scan (TIFF slices / multi-page TIFF / raw + .mhd) -> porous-wall level set.
#include <CLI/CLI.hpp>

namespace hfdib {

/// Registers the subcommand on app; the returned callback runs it (exit code) when chosen.
std::function<int()> addCt2VdbCommand(CLI::App& app);

}  // namespace hfdib
