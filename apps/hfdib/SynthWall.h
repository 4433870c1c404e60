#pragma once
// `hfdib synthwall`: writes a synthetic porous filter wall as an 8-bit TIFF stack (for tests and
// examples of `hfdib ct2vdb`).
#include <CLI/CLI.hpp>

#include <functional>

namespace hfdib {

/// Registers the subcommand; the returned callback runs it (exit code) when chosen, else -1.
std::function<int()> addSynthWallCommand(CLI::App& app);

}  // namespace hfdib
