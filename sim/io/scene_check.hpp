// Validation of a loaded scene or panel spec: the range and value rules of every key of a
// table (check_table), the rules of one view (check_view), and validate()'s cross-key rules.
//
// Private to sim/io.
#pragma once

#include <string>
#include <vector>

#include "sim/io/scene_keys.hpp"
#include "sim/model/diagnostic.hpp"

namespace magbeads::sim::scene_detail {

/// The range and value rules of every key of table, each problem a Diagnostic at prefix +
/// its key; file_stems: also that Flag::filename values can name a file (views name their
/// movies, panels' views name nothing).
template <class S>
void check_table(const std::vector<Key<S>>& table, const S& cs, const std::string& prefix, std::vector<Diagnostic>& out,
                 bool file_stems = true);

/// The rules of one view with its keys' prefix ("output.views[0]."): each key's range, and
/// the windows well ordered; films: also the rules a scene's filmed views add (even sizes
/// for H.264, something written, names usable as file stems, an increasing color_range).
void check_view(const ViewSpec& v, const std::string& pre, bool films, std::vector<Diagnostic>& out);

}  // namespace magbeads::sim::scene_detail
