#include "run/TimeLoop.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <optional>
#include <regex>

#include "engine/Errors.h"
#include "engine/Log.h"
#include "run/RunOutput.h"
#include "run/StepRule.h"

namespace hfdib::run {
namespace fs = std::filesystem;

namespace {

std::atomic<int> gStopSignal{0};
extern "C" void onStopSignal(int sig) { gStopSignal.store(sig); }

/// SIGINT / SIGTERM set a flag for the loop to stop after the step in progress; the previous
/// handlers come back when the loop ends.
class StopSignals {
 public:
  StopSignals() {
    gStopSignal.store(0);
    previousInt_ = std::signal(SIGINT, onStopSignal);
    previousTerm_ = std::signal(SIGTERM, onStopSignal);
  }
  ~StopSignals() {
    std::signal(SIGINT, previousInt_);
    std::signal(SIGTERM, previousTerm_);
  }
  int received() const { return gStopSignal.load(); }

 private:
  void (*previousInt_)(int) = SIG_DFL;
  void (*previousTerm_)(int) = SIG_DFL;
};

const std::regex kCheckpointName(R"(checkpoint_(\d{8})\.h5)");

std::string checkpointPath(const std::string& dir, long step) {
  return fmt::format("{}/checkpoint_{:08d}.h5", dir, step);
}

/// The checkpoints in dir, by step, oldest first.
std::vector<std::pair<long, std::string>> checkpointsIn(const std::string& dir) {
  std::vector<std::pair<long, std::string>> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, kCheckpointName))
      found.emplace_back(std::stol(m[1].str()), e.path().string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

/// The loop's own part of a checkpoint: the snapshot counter, the next snapshot time and the
/// sizes of the appended outputs.
struct LoopState {
  int snapshot = 0;
  double nextSnapshot = 1e300;
};

void writeCheckpoint(const Stepper& s, const std::string& dir, const LoopState& loop) {
  const std::string path = checkpointPath(dir, s.steps());
  CheckpointWriter out(path, s.kind());
  out.putInt("loop/step", s.steps());
  out.put("loop/time", s.time());
  out.putInt("loop/snapshot", loop.snapshot);
  out.put("loop/next_snapshot", loop.nextSnapshot);
  for (const std::string& name : s.appendedFiles()) {
    std::error_code ec;
    const auto size = fs::file_size(dir + "/" + name, ec);
    out.putInt("loop/files/" + name, ec ? -1 : int64_t(size));
  }
  s.save(out);
  out.commit();
  // The last two are kept: a crash while writing one leaves the one before whole.
  const auto all = checkpointsIn(dir);
  for (size_t i = 0; i + 2 < all.size(); ++i) fs::remove(all[i].second);
  logger().info("checkpoint written at step {} ({})", s.steps(), path);
}

/// Restores the stepper and the loop state (nothing is written yet).
LoopState restoreCheckpoint(Stepper& s, const CheckpointReader& in) {
  in.expectKind(s.kind());
  s.restore(in);
  LoopState loop;
  loop.snapshot = int(in.integer("loop/snapshot"));
  loop.nextSnapshot = in.real("loop/next_snapshot");
  logger().info("restarted from {} at step {}, t = {:.6g} s", in.path(), s.steps(), s.time());
  return loop;
}

/// Cuts the appended outputs back to their size at the checkpoint (rows written after it,
/// before the run stopped, would come twice).
void truncateOutputs(const Stepper& s, const CheckpointReader& in, const std::string& dir) {
  const std::string& path = in.path();
  for (const std::string& name : s.appendedFiles()) {
    const std::string file = dir + "/" + name;
    const int64_t size = in.integer("loop/files/" + name);
    std::error_code ec;
    const auto now = fs::file_size(file, ec);
    if (size < 0) continue;
    if (ec || int64_t(now) < size)
      throw InputError(fmt::format("--restart {}: {} is {} (it had {} bytes at the checkpoint); "
                                   "restart into the run's own output folder",
                                   path, file, ec ? "missing" : "shorter", size));
    fs::resize_file(file, uintmax_t(size));
  }
}

}  // namespace

std::string latestCheckpoint(const std::string& dir) {
  const auto all = checkpointsIn(dir);
  return all.empty() ? "" : all.back().second;
}

std::string resolveRestart(const std::string& restart, const std::string& outputDir) {
  const std::string where = restart == "latest" ? outputDir : restart;
  if (!fs::is_directory(where)) return where;
  const std::string latest = latestCheckpoint(where);
  if (latest.empty())
    throw InputError(fmt::format("--restart: no checkpoint (checkpoint_NNNNNNNN.h5) in '{}'",
                                 where));
  return latest;
}


RunSummary runTimeLoop(Stepper& s, const TimeControl& tc, const OutputControl& oc,
                       const ParameterSet& params, const RunOptions& options) {
  const std::string& dir = options.outputDir;
  const bool restarted = !options.restartPath.empty();
  LoopState loop;
  loop.nextSnapshot = oc.fieldsInterval > 0 ? oc.fieldsInterval : 1e300;
  std::optional<CheckpointReader> checkpoint;
  if (restarted) {
    checkpoint.emplace(resolveRestart(options.restartPath, dir));
    loop = restoreCheckpoint(s, *checkpoint);
  }
  detail::prepareRunFolder(params, options);
  if (checkpoint) truncateOutputs(s, *checkpoint, dir);
  checkpoint.reset();
  s.openOutputs(restarted);
  StopSignals signals;
  ProgressReporter progress(tc.endTime, tc.maxSteps, s.steps(), s.time());
  std::string lastGood = "none";
  auto lastCheckpoint = std::chrono::steady_clock::now();
  bool rowWritten = true, snapped = false;
  RunSummary summary;
  double dt = 0;
  while (!(tc.maxSteps > 0 && s.steps() >= tc.maxSteps) &&
         tc.endTime - s.time() > 1e-12 * std::max(1.0, tc.endTime)) {
    s.beforeStep(lastGood);
    const double remaining = tc.endTime - s.time();
    dt = s.stepLimit(tc);
    dt = std::min({dt, tc.dtMax, remaining});
    if (!std::isfinite(dt)) dt = std::min(tc.dtMax, remaining);
    dt = stepBeforeEnd(dt, remaining);
    if (!(dt > 0))
      throw SimulationError(fmt::format("step {} (t = {:.6g} s): the time step {} is not positive",
                                        s.steps(), s.time(), dt));
    StepReport report;
    try {
      report = s.step(dt);
    } catch (const SimulationError& e) {
      const std::string advice = s.advice();
      throw SimulationError(fmt::format("{} (t = {:.6g} s); stopping. Last good snapshot: {}.{}{}",
                                        s.describe(e.what()), s.time(), lastGood,
                                        advice.empty() ? "" : " ", advice));
    }
    s.check(dt, lastGood);
    rowWritten = s.steps() % oc.seriesEvery == 0;
    if (rowWritten) s.writeRow(dt);
    if (s.steps() % oc.progressEvery == 0)
      progress.report(s.steps(), s.time(), dt, report.cfl, report.divergence,
                      report.pressureIterations, report.extra);
    snapped = s.time() >= loop.nextSnapshot - 1e-12 * loop.nextSnapshot;
    if (snapped) {
      lastGood = s.writeSnapshot(loop.snapshot++);
      loop.nextSnapshot += oc.fieldsInterval;
    }
    const double sinceCheckpoint =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - lastCheckpoint).count();
    if ((oc.checkpointSeconds > 0 && sinceCheckpoint >= oc.checkpointSeconds) ||
        (oc.checkpointEvery > 0 && s.steps() % oc.checkpointEvery == 0)) {
      writeCheckpoint(s, dir, loop);
      lastCheckpoint = std::chrono::steady_clock::now();
    }
    if (tc.steadyTolerance > 0) {
      const double change = s.steadiness(dt);
      if (change >= 0 && change < tc.steadyTolerance) {
        logger().info("steady state reached at step {} (t = {:.6g} s)", s.steps(), s.time());
        break;
      }
    }
    if (const int sig = signals.received()) {
      logger().warn("stopped by signal {} ({}) after step {} (t = {:.6g} s): writing the "
                    "checkpoint and the outputs",
                    sig, sig == SIGINT ? "SIGINT" : "SIGTERM", s.steps(), s.time());
      summary.interrupted = true;
      break;
    }
  }
  // The checkpoint first: it records the outputs as a run that goes on would have them, so that
  // a restart overwrites the final row and snapshot below with the continued ones.
  if (oc.checkpoints()) writeCheckpoint(s, dir, loop);
  if (!rowWritten) s.writeRow(dt);
  if (!snapped) lastGood = s.writeSnapshot(loop.snapshot);
  summary.steps = s.steps();
  summary.time = s.time();
  summary.wallSeconds = progress.wallSeconds();
  summary.lastSnapshot = lastGood;
  s.finish(summary);
  return summary;
}

}  // namespace hfdib::run
