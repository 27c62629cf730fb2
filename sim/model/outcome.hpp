// How a run (or a command) ends, and the exit code of each ending: the one table that the
// command's exit status (app/exit_code.hpp), the renderer's commands (render/) and a sweep's
// exit_code column (sim/run/sweep.hpp) all read.  A new outcome is one value of RunOutcome
// and one row of kOutcomes.
#pragma once

#include <optional>
#include <string>

namespace magbeads::sim {

/// How a run ended (the command turns it into its exit code, kOutcomes).
enum class RunOutcome {
  ok,           ///< the run finished
  internal,     ///< a bug or an unexpected system error
  bad_input,    ///< bad scene, bad file, bad output folder: nothing was written
  numerical,    ///< the run became unstable: outputs up to that moment are kept
  interrupted,  ///< request_stop(): the run stopped after a step, outputs finalised
  io,           ///< a file operation failed (disk full, file-size limit, read-only or vanished folder, I/O error):
                ///< the run stopped; its last checkpoint, if any, is intact for --resume
};

/// One outcome, the exit code of `magbeads` for it, and what that code means (for --help).
struct OutcomeCode {
  RunOutcome outcome;
  int exit_code;
  const char* meaning;
};

/// Every outcome with its exit code, in the order of the codes.
inline constexpr OutcomeCode kOutcomes[] = {
    {RunOutcome::ok, 0, "ok"},
    {RunOutcome::internal, 1, "internal error"},
    {RunOutcome::bad_input, 2, "bad input"},
    {RunOutcome::numerical, 3, "numerical failure"},
    {RunOutcome::interrupted, 4, "interrupted"},
    {RunOutcome::io, 5, "I/O fault"},
};

/// The exit code of an outcome (kOutcomes).
constexpr int exit_code(RunOutcome o) {
  for (const OutcomeCode& c : kOutcomes)
    if (c.outcome == o) return c.exit_code;
  return 1;  // unreachable while every outcome has its row
}

/// The outcome whose exit code is code; none for a code of no outcome (-1: not run).
constexpr std::optional<RunOutcome> outcome_of_exit_code(int code) {
  for (const OutcomeCode& c : kOutcomes)
    if (c.exit_code == code) return c.outcome;
  return std::nullopt;
}

/// "exit codes: 0 ok, 1 internal error, ...", the line --help ends with.
inline std::string exit_codes_text() {
  std::string s = "exit codes:";
  for (const OutcomeCode& c : kOutcomes)
    s += (c.exit_code ? ", " : " ") + std::to_string(c.exit_code) + " " + c.meaning;
  return s;
}

}  // namespace magbeads::sim
