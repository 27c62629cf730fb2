// The exit codes of the `magbeads` command: the outcomes' table (sim/model/outcome.hpp), named
// for the command's own returns.
#pragma once

#include "sim/model/outcome.hpp"

namespace magbeads::app {

using sim::exit_code;

// Exit codes of the `magbeads` command, each that of its outcome.
/// Success.
inline constexpr int exit_ok = exit_code(sim::RunOutcome::ok);
/// A bug or an unexpected system error.
inline constexpr int exit_internal = exit_code(sim::RunOutcome::internal);
/// Bad scene, bad file, bad option: nothing was written.
inline constexpr int exit_bad_input = exit_code(sim::RunOutcome::bad_input);
/// The run became unstable: outputs up to that moment are kept.
inline constexpr int exit_numerical = exit_code(sim::RunOutcome::numerical);
/// SIGINT/SIGTERM: the run stopped after a step, outputs finalised.
inline constexpr int exit_interrupted = exit_code(sim::RunOutcome::interrupted);
/// A file operation failed (disk full, file-size limit, read-only or vanished folder, I/O error):
/// the message names file, operation and cause, and which checkpoint is intact.
inline constexpr int exit_io = exit_code(sim::RunOutcome::io);

}  // namespace magbeads::app
