#pragma once
// Logging: one logger writing to the console and, once a run folder exists, to OUTDIR/run.log.
#include <spdlog/spdlog.h>

#include <string>

namespace hfdib {

/// The project logger (console only until attachLogFile is called).
spdlog::logger& logger();
/// Adds OUTDIR/run.log as a second sink.
void attachLogFile(const std::string& path);
/// Sets verbosity: "quiet" (warnings), "normal", "debug".
void setVerbosity(const std::string& level);

}  // namespace hfdib
