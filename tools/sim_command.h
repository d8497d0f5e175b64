#pragma once
// `sensable sim walk SCENARIO.yaml`: closed-loop walking runs (bench/walk_sim.h),
// with a JSON log of every step and a top-down PNG per run, and a table of outcomes,
// collisions, step-overs and planning times; with perception, how far what it saw
// was from the truth.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace sensable::tools {

struct SimWalkOptions {
  std::string scenario, out_dir, device;
  int runs = 0;                        // 0: the scenario's own
  int first_run = 0;                   // index of the first run made (to repeat one of a series)
  std::optional<bool> velocities;      // override the scenario's velocities_known
  double budget = 0, duration = 0;     // 0: the scenario's own
  int pictures = 10;                   // PNGs for the first runs (failed runs always get one)
  std::string perception;              // override the scenario's perception type
  std::string clock;                   // wall or simulated; empty: the scenario's
  double expansion_rate = 0;           // expansions a simulated second; 0: the scenario's
};

void addSimWalkOptions(CLI::App& app, SimWalkOptions& options);
int runSimWalk(const SimWalkOptions& options);  // 0: every run succeeded; 1: some did not

}  // namespace sensable::tools
