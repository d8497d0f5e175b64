#pragma once
// `sensable bench run SUITE.yaml`: tracks every sequence of a benchmark suite
// (bench/suite.h), with ViSP's edge tracker beside ours on the same frames when it can
// run. OUTDIR receives report.json (the whole result, see docs/bench_report.md) and
// summary.md (a table per sequence and overall). Both are rewritten after each
// sequence, so an interrupted run leaves the finished sequences' results, valid,
// with the ones not run listed.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

namespace sensable::tools {

struct BenchRunOptions {
  std::string suite;
  std::string out_dir = "bench_out";
  std::string baseline = "visp";  // or "none"
  std::string device;
  int max_frames = 0;   // per sequence; 0: all of them
  int timed_every = 10;  // one frame in this many runs with per-pass GPU timestamps
  int jobs = 1;          // sequences run at once, each by a child `sensable` process
  std::string only;      // run just this sequence of the suite
  bool overlay = true;   // draw the worst sequence's overlay frames at the end
};

// Where a run is, after each tracked frame.
struct Progress {
  std::string sequence;
  std::size_t index = 0, count = 0;  // of the sequence in the suite
  std::size_t frame = 0;             // just tracked
  std::size_t frames = 0;            // in the sequence; 0 when not known ahead (a video)
  double seconds = 0;                // since the sequence started
};
using FrameProgress = std::function<void(const Progress&)>;

// Returns 0, or 130 when `stop` became true (SIGINT in the CLI) before the end; the
// sequence then running is left out and reported as not run. With jobs > 1 the
// sequences run in child processes of this executable (so only from `sensable`), their
// reports merged in suite order; a child that fails leaves its sequence not run, and
// the status is then 1.
int runBenchSuite(const BenchRunOptions& options, const std::atomic<bool>& stop, const FrameProgress& progress = {});

}  // namespace sensable::tools
