// hfdib: the HFDIB-VDB command. Thin main over the library: parse, dispatch, map errors to exit
// codes (2 bad input, 3 simulation failure, 4 I/O, 1 anything else).
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "engine/Version.h"
#include "apps/hfdib/Ct2Vdb.h"
#include "apps/hfdib/SynthWall.h"
#include "run/Simulation.h"

int main(int argc, char** argv) {
  using namespace hfdib;
  CLI::App app{"HFDIB-VDB: resolved particle-laden flows on sparse OpenVDB grids"};
  app.require_subcommand(0, 1);
  bool printDefaults = false, printDocs = false, version = false;
  app.add_flag("--print-defaults", printDefaults, "Print a fully commented default case file");
  app.add_flag("--print-casefile-docs", printDocs, "Print the Markdown table of all case keys");
  app.add_flag("--version", version, "Print the version");

  auto* run = app.add_subcommand("run", "Run a case file");
  std::string casePath, outDir, verbosity = "normal";
  std::vector<std::string> overrides;
  int threads = 0;
  bool dryRun = false;
  run->add_option("case", casePath, "Case file (TOML)")->required();
  run->add_option("--set", overrides, "Override a key: --set fluid.viscosity=0.001")
      ->take_all();
  run->add_option("-o,--output", outDir, "Output folder (default: out/<case name>)");
  run->add_option("--threads", threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--dry-run", dryRun, "Check the case and print the setup; write nothing");
  std::string restart;
  run->add_option("--restart", restart,
                  "Continue from a checkpoint: a checkpoint_NNNNNNNN.h5 file, a folder (its latest "
                  "checkpoint), or nothing (the latest in the output folder)")
      ->expected(0, 1);
  run->add_option("--log", verbosity, "Verbosity: quiet, normal, debug")
      ->check(CLI::IsMember({"quiet", "normal", "debug"}));

  auto ct2vdb = addCt2VdbCommand(app);
  auto synthwall = addSynthWallCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (version) {
      std::cout << "hfdib " << HFDIB_VERSION << "\n";
      return 0;
    }
    if (printDefaults || printDocs) {
      const ParameterSet p = makeParameterSet();
      if (printDefaults)
        std::cout << "# HFDIB-VDB " << HFDIB_VERSION << " default case (every key, commented)\n"
                  << p.toToml(true);
      else
        std::cout << p.toMarkdown();
      return 0;
    }
    if (const int rc = ct2vdb(); rc >= 0) return rc;
    if (const int rc = synthwall(); rc >= 0) return rc;
    if (!*run) {
      std::cout << app.help();
      return 2;
    }
    setVerbosity(verbosity);
    std::unique_ptr<tbb::global_control> threadLimit;
    if (threads > 0)
      threadLimit = std::make_unique<tbb::global_control>(
          tbb::global_control::max_allowed_parallelism, size_t(threads));
    ParameterSet params = makeParameterSet();
    params.readFile(casePath);
    for (const auto& o : overrides) params.applyOverride(o);
    RunOptions options;
    options.caseSource = casePath;
    options.dryRun = dryRun;
    options.restartPath = run->count("--restart") ? (restart.empty() ? "latest" : restart) : "";
    options.outputDir =
        outDir.empty() ? "out/" + std::filesystem::path(casePath).stem().string() : outDir;
    const RunSummary summary = runCase(params, options);
    return summary.interrupted ? kExitInterrupted : 0;
  } catch (const InputError& e) {
    logger().error("{}", e.what());
    return 2;
  } catch (const SimulationError& e) {
    logger().error("{}", e.what());
    return 3;
  } catch (const IoError& e) {
    logger().error("{}", e.what());
    return 4;
  } catch (const std::exception& e) {
    logger().error("internal error: {}", e.what());
    return 1;
  }
}
