// The words of the scene loader's messages: numbers and quantities written as a person
// writes them, and the "did you mean" suggestions for misspelt keys and values.
//
// Private to sim/io.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/io/units.hpp"
#include "sim/model/diagnostic.hpp"

namespace magbeads::sim::scene_detail {

/// Short human form with sig significant digits: 0.915, 3.2e-4, 5e-5, 2291.
std::string num(double v, int sig = 3);
/// A value with its unit, in the unit a person would write (mm for beads, G for fields).
std::string show(double v, Dim d, int sig = 3);
/// Exact form for resolved_yaml: the shortest text that reads back as the same double.
std::string exact(double v);

/// "unknown key" for a dotted scene key, with a suggestion where one is close.
std::string unknown_key_message(const std::string& dotted);
/// "unknown WHAT", with "did you mean `PREFIX<candidate>`?" where one is close.
std::string unknown_word_message(const std::string& what, const std::string& word,
                                 const std::vector<std::string>& candidates, const std::string& prefix);
/// The names joined by ", ".
std::string one_of(const std::vector<std::string>& names);

}  // namespace magbeads::sim::scene_detail
