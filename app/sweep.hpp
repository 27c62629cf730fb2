// `magbeads sweep`: every variant of a sweep scene, on one process or spread over MPI ranks.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "sim/io/scene.hpp"

namespace magbeads::app {

/// The command line of `magbeads sweep`.
struct SweepArgs {
  std::string scene;              ///< the sweep scene
  std::string outdir;             ///< -o DIR (required)
  std::vector<std::string> sets;  ///< --set overrides (and --threads as run.threads=N)
  bool force = false;             ///< --force
  bool resume = false;            ///< --resume
  /// Loads the sweep: sim::load_sweep with the command line's load options.
  std::function<sim::Sweep(const std::string& scene, const std::vector<std::string>& sets)> load;
};

/// Runs the sweep.  Initialises MPI only when this process was started by mpirun (and the
/// build has MPI); then variant v belongs to rank v mod size and rank 0 writes the table.
/// Returns the exit code (that of sim::sweep_outcome, or 2 for bad input).
int cmd_sweep(const SweepArgs& a, std::ostream& err);

}  // namespace magbeads::app
