// The conversions of values: a YAML node into a field of a key table, with its unit
// (units.hpp), its type and its list shape checked; a problem becomes a diagnostic at the
// value's own line and column, and the field keeps its default.
//
// Private to sim/io.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/io/scene_keys.hpp"
#include "sim/io/scene_yaml.hpp"

namespace magbeads::sim::scene_detail {

/// A real quantity in dimension d ("1.8 mm", or a plain SI number); throws ValueError.
double read_real(const YAML::Node& n, Dim d);

/// A relative path made absolute against base (and normalised); empty stays empty.
std::string resolve_path(const std::string& file, const std::filesystem::path& base);

/// Converts one value into the field of key k of s.  Errors become diagnostics at where (or
/// at the part of the value that is wrong), and the key goes into L.failed.  dotted is the
/// full key for diagnostics; base resolves relative paths (Flag::path).
template <class S>
void apply_value(Loader& L, const Key<S>& k, S& s, const YAML::Node& v, const std::string& dotted, const Origin& where,
                 bool from_set, const std::filesystem::path& base);

/// Reads one view, a map of view_table() keys, into vs (scenes' output.views[i], panels'
/// view); false, with a diagnostic at key, when it is not a map.  where locates keys that
/// have no mark of their own.
bool read_view(Loader& L, const YAML::Node& e, const std::string& key, const Origin& where, bool from_set,
               ViewSpec& vs);

/// field.b -> points {{0, B}}; ok cleared (with a diagnostic) on a bad value.
std::vector<FieldPoint> field_from_b(Loader& L, const Assign& a, bool& ok);
/// field.ramp -> points {{start, from}, {start + |to - from|/rate, to}}; ok cleared on a problem.
std::vector<FieldPoint> field_from_ramp(Loader& L, const Assign& a, bool& ok);

/// contact.calibration -> contact.e_floor and contact.floor_tilt_max: a named point of Fig. 3's
/// curve of equal width (sim/model/params.hpp, calibrations).  Either the name or the numbers.
void apply_calibration(Loader& L, const std::map<std::string, const Assign*>& final_of, Params& p);

}  // namespace magbeads::sim::scene_detail
