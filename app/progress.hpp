// The progress of a run on its log (sim::RunOptions::progress): a bar redrawn in place when
// stderr is a terminal, a plain line every 5 s otherwise.
#pragma once

#include <functional>
#include <iosfwd>

#include "sim/run/run.hpp"

namespace magbeads::app {

/// A progress report that writes to out, for one run.
std::function<void(const sim::RunProgress&)> progress_bar(std::ostream& out);

}  // namespace magbeads::app
