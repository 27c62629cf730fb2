// The exit codes of the `magbeads` command, and the run outcomes they report.
#pragma once

#include "sim/run/run.hpp"

namespace magbeads::app {

/// Exit codes of the `magbeads` command.
enum ExitCode : int {
  exit_ok = 0,           ///< success
  exit_internal = 1,     ///< a bug or an unexpected system error
  exit_bad_input = 2,    ///< bad scene, bad file, bad option: nothing was written
  exit_numerical = 3,    ///< the run became unstable: outputs up to that moment are kept
  exit_interrupted = 4,  ///< SIGINT/SIGTERM: the run stopped after a step, outputs finalised
  exit_io = 5,           ///< a file operation failed (disk full, file-size limit, read-only or vanished folder, I/O
                         ///< error): the message names file, operation and cause, and which checkpoint is intact
};

/// The exit code of a run's (or a sweep's) outcome.
constexpr int exit_code(sim::RunOutcome o) {
  switch (o) {
    case sim::RunOutcome::ok: return exit_ok;
    case sim::RunOutcome::internal: return exit_internal;
    case sim::RunOutcome::bad_input: return exit_bad_input;
    case sim::RunOutcome::numerical: return exit_numerical;
    case sim::RunOutcome::interrupted: return exit_interrupted;
    case sim::RunOutcome::io: return exit_io;
  }
  return exit_internal;
}

}  // namespace magbeads::app
