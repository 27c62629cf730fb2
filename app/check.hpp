// The report of `magbeads check`: a scene's derived quantities and stability margins.
#pragma once

#include <iosfwd>

#include "sim/model/params.hpp"

namespace magbeads::app {

/// Prints the derived quantities and stability margins of p.
void print_check(const sim::Params& p, std::ostream& out);

}  // namespace magbeads::app
