// The conversions of values (scene_values.hpp): scalars with units, lists, choices, the
// field's three forms, views, films.
#include "sim/io/scene_values.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <map>
#include <optional>
#include <string_view>
#include <type_traits>
#include <variant>

#include "sim/io/scene_text.hpp"

namespace magbeads::sim::scene_detail {

namespace {

// Scalar conversions; each throws ValueError.

std::string expect_of(Dim d) {
  if (d == Dim::none) return "a number";
  return "a " + dim_name(d) + " such as " + dim_example(d);
}

const std::string& scalar(const YAML::Node& n, const std::string& expected) {
  if (!n.IsDefined() || n.IsNull()) throw ValueError{"missing value (expected " + expected + ")", {}};
  if (!n.IsScalar()) throw ValueError{"expected " + expected + ", got " + kind_of(n), n};
  return n.Scalar();
}

}  // namespace

double read_real(const YAML::Node& n, Dim d) {
  const std::string& s = scalar(n, expect_of(d));
  try {
    return parse_quantity(s, d);
  } catch (const UnitError& e) {
    throw ValueError{e.what(), n};
  }
}

namespace {

bool read_bool(const YAML::Node& n) {
  const std::string& s = scalar(n, "true or false");
  static const std::vector<std::string> yes = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const std::vector<std::string> no = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
  if (std::find(yes.begin(), yes.end(), s) != yes.end()) return true;
  if (std::find(no.begin(), no.end(), s) != no.end()) return false;
  throw ValueError{"expected true or false, got \"" + s + "\"", n};
}

template <class T>
T read_integer(const YAML::Node& n) {
  const std::string& s = scalar(n, "an integer");
  std::string_view v = s;
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  T out{};
  auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (ec == std::errc::result_out_of_range) throw ValueError{"\"" + s + "\" is out of range", n};
  if (ec != std::errc() || ptr != v.data() + v.size() || v.empty()) {
    if (std::is_unsigned_v<T> && !v.empty() && v.front() == '-')
      throw ValueError{"expected a non-negative integer, got \"" + s + "\"", n};
    throw ValueError{"expected an integer, got \"" + s + "\"", n};
  }
  return out;
}

int read_choice(const YAML::Node& n, const std::vector<std::string>& names) {
  const std::string& s = scalar(n, "one of " + one_of(names));
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) return static_cast<int>(i);
  std::string msg = "unknown value \"" + s + "\", expected one of " + one_of(names);
  if (auto best = did_you_mean(s, names)) msg += "; did you mean `" + *best + "`?";
  throw ValueError{msg, n};
}

std::string read_text(const YAML::Node& n) {
  if (n.IsDefined() && n.IsNull()) return "";
  return scalar(n, "a string");
}

}  // namespace

// Applying values to fields.

std::string resolve_path(const std::string& file, const std::filesystem::path& base) {
  if (file.empty()) return file;
  std::filesystem::path p(file);
  if (p.is_relative()) p = base / p;
  std::error_code ec;
  auto abs = std::filesystem::absolute(p, ec);
  if (!ec) p = abs;
  return p.lexically_normal().string();
}

namespace {

std::vector<double> read_reals(Loader& L, const YAML::Node& n, Dim d, bool any_dim,
                               const std::vector<std::size_t>& lens, const std::string& key, const Origin& where,
                               bool from_set, bool& ok) {
  std::vector<double> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence())
    throw ValueError{"expected a list such as [" +
                         std::string(lens.size() > 1 && lens[1] == 4 ? "0, 0, 10 mm, 10 mm" : "0, 1") + "], got " +
                         kind_of(n),
                     n};
  std::optional<Dim> seen_dim;
  std::size_t i = 0;
  for (const auto& e : n) {
    const Origin eo = L.at(e, where, from_set);
    try {
      if (any_dim) {
        const std::string& s = scalar(e, "a number or quantity");
        Quantity q;
        try {
          q = parse_quantity_any(s);
        } catch (const UnitError& u) {
          throw ValueError{u.what(), e};
        }
        if (q.has_unit) {
          if (seen_dim && *seen_dim != q.dim)
            throw ValueError{
                "\"" + s + "\" has dimension " + dim_name(q.dim) + ", the other end has " + dim_name(*seen_dim), e};
          seen_dim = q.dim;
        }
        out.push_back(q.value);
      } else {
        out.push_back(read_real(e, d));
      }
    } catch (const ValueError& ve) {
      L.error(ve.node.IsDefined() ? L.at(ve.node, eo, from_set) : eo, key + "[" + std::to_string(i) + "]", ve.message);
      ok = false;
    }
    ++i;
  }
  if (!lens.empty() && std::find(lens.begin(), lens.end(), out.size()) == lens.end() && ok) {
    std::string want;
    for (std::size_t j = 0; j < lens.size(); ++j) want += (j ? " or " : "") + std::to_string(lens[j]);
    L.error(where, key, "expected a list of " + want + " values, got " + std::to_string(n.size()));
    ok = false;
  }
  return out;
}

std::vector<ViewSpec> read_views(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok);
std::vector<FilmSpec> read_films(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok);

}  // namespace

// Converts one value into the field of key k of s.  Errors become diagnostics; ok is
// cleared when any part fails.  dotted is the full key for diagnostics.
template <class S>
void apply_value(Loader& L, const Key<S>& k, S& s, const YAML::Node& v, const std::string& dotted, const Origin& where,
                 bool from_set, const std::filesystem::path& base) {
  bool ok = true;
  L.origins[dotted] = where;
  try {
    std::visit(
        [&](auto&& ref) {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, Acc<S, double>>) {
            ref(s) = read_real(v, k.dim);
          } else if constexpr (std::is_same_v<R, Acc<S, bool>>) {
            ref(s) = read_bool(v);
          } else if constexpr (std::is_same_v<R, Acc<S, int>>) {
            ref(s) = read_integer<int>(v);
          } else if constexpr (std::is_same_v<R, Acc<S, std::uint64_t>>) {
            ref(s) = read_integer<std::uint64_t>(v);
          } else if constexpr (std::is_same_v<R, Acc<S, std::string>>) {
            std::string text = read_text(v);
            if (k.flag == Flag::path) text = resolve_path(text, base);
            ref(s) = text;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<double>>>) {
            auto vals = read_reals(L, v, k.dim, k.flag == Flag::any_dim, k.lens, dotted, where, from_set, ok);
            if (ok) ref(s) = vals;
          } else if constexpr (std::is_same_v<R, Choice<S>>) {
            ref.set(s, read_choice(v, ref.names));
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FieldPoint>>>) {
            if (v.IsNull()) throw ValueError{"missing value (expected a list of [t, B] pairs)", {}};
            if (!v.IsSequence())
              throw ValueError{"expected a list of [t, B] pairs such as [[0 s, 0 G], [10 s, 300 G]], got " + kind_of(v),
                               v};
            std::vector<FieldPoint> pts;
            std::size_t i = 0;
            for (const auto& e : v) {
              const Origin eo = L.at(e, where, from_set);
              const std::string ek = dotted + "[" + std::to_string(i++) + "]";
              L.origins[ek] = eo;
              try {
                if (!e.IsSequence() || e.size() != 2)
                  throw ValueError{"expected a [t, B] pair such as [10 s, 300 G], got " +
                                       (e.IsSequence() ? "a list of " + std::to_string(e.size()) : kind_of(e)),
                                   e};
                pts.push_back(FieldPoint{read_real(e[0], Dim::time), read_real(e[1], Dim::field)});
              } catch (const ValueError& ve) {
                L.error(ve.node.IsDefined() ? L.at(ve.node, eo, from_set) : eo, ek, ve.message);
                ok = false;
              }
            }
            if (ok) ref(s) = pts;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<ViewSpec>>>) {
            auto views = read_views(L, v, dotted, where, from_set, ok);
            if (ok) ref(s) = views;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FilmSpec>>>) {
            auto films = read_films(L, v, dotted, where, from_set, ok);
            if (ok) ref(s) = films;
          }
        },
        k.ref);
  } catch (const ValueError& ve) {
    L.error(ve.node.IsDefined() ? L.at(ve.node, where, from_set) : where, dotted, ve.message);
    ok = false;
  }
  if (!ok) L.failed.insert(dotted);
}

// Reads one view, a map of view_table() keys, into vs (scenes' output.views[i], panels'
// view); false, with a diagnostic at key, when it is not a map.  where locates keys that
// have no mark of their own.
bool read_view(Loader& L, const YAML::Node& e, const std::string& key, const Origin& where, bool from_set,
               ViewSpec& vs) {
  const Origin eo = L.at(e, where, from_set);
  if (!e.IsMap()) {
    L.error(eo, key, "expected a map of view keys such as {name: top, view: top}, got " + kind_of(e));
    return false;
  }
  std::vector<std::string> names;
  for (const auto& k : view_table()) names.push_back(k.name);
  L.origins[key] = eo;
  for_each_pair(
      L, e, key + ".", where, from_set,
      [&](const std::string& field, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        const auto* k = find_key(view_table(), field);
        if (!k) {
          L.error(ko, key + "." + field, unknown_word_message("view key", field, names, key + "."));
          return;
        }
        // A field that fails is reported and keeps its default (its key is in
        // L.failed, so validate() does not blame it again); the others still count.
        apply_value(L, *k, vs, val, key + "." + field, vo, from_set, {});
      });
  return true;
}

namespace {

std::vector<ViewSpec> read_views(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok) {
  std::vector<ViewSpec> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence())
    throw ValueError{"expected a list of views (maps such as {name: top, view: top}), got " + kind_of(n), n};
  std::size_t i = 0;
  for (const auto& e : n) {
    ViewSpec vs;
    if (!read_view(L, e, key + "[" + std::to_string(i++) + "]", where, from_set, vs)) {
      ok = false;
      continue;
    }
    out.push_back(vs);
  }
  return out;
}

// Reads a map of table's keys into obj (a film, a film's panel, a chart); what names the keys
// in messages; skip lists keys the caller reads itself (given to it through `other`).  False,
// with a diagnostic at key, when the node is not a map.
template <class S, class Other>
bool read_map(Loader& L, const YAML::Node& e, const std::string& key, const Origin& where, bool from_set,
              const std::vector<Key<S>>& table, const std::string& what, std::initializer_list<const char*> skip,
              S& obj, Other&& other) {
  const Origin eo = L.at(e, where, from_set);
  std::vector<std::string> names;
  for (const auto& k : table) names.push_back(k.name);
  for (const char* m : skip) names.emplace_back(m);
  if (!e.IsMap()) {
    L.error(eo, key, "expected a map of " + what + " keys (" + one_of(names) + "), got " + kind_of(e));
    return false;
  }
  L.origins[key] = eo;
  for_each_pair(
      L, e, key + ".", where, from_set,
      [&](const std::string& field, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        if (std::find(skip.begin(), skip.end(), field) != skip.end()) {
          other(field, val, ko, vo);
          return;
        }
        const auto* k = find_key(table, field);
        if (!k) {
          L.error(ko, key + "." + field, unknown_word_message(what + " key", field, names, key + "."));
          return;
        }
        apply_value(L, *k, obj, val, key + "." + field, vo, from_set, {});
      });
  return true;
}

// One panel of a film: film_panel_table() keys and exactly one of view: and chart:.
bool read_film_panel(Loader& L, const YAML::Node& e, const std::string& key, const Origin& where, bool from_set,
                     FilmPanel& fp) {
  int kinds = 0;
  const bool map = read_map(
      L, e, key, where, from_set, film_panel_table(), "film panel", {"view", "chart"}, fp,
      [&](const std::string& field, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        if (++kinds > 1) L.error(ko, key + "." + field, "a panel is a view or a chart, not both");
        if (field == "view") {
          fp.kind = FilmPanel::Kind::view;
          if (!read_view(L, val, key + ".view", vo, from_set, fp.view)) L.failed.insert(key + ".view");
        } else {
          fp.kind = FilmPanel::Kind::chart;
          if (!read_map(L, val, key + ".chart", vo, from_set, chart_table(), "chart", {}, fp.chart, [](auto&&...) {}))
            L.failed.insert(key + ".chart");
        }
      });
  if (map && kinds == 0) L.error(L.at(e, where, from_set), key, "missing view: or chart: (what the panel draws)");
  return map;
}

std::vector<FilmSpec> read_films(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok) {
  std::vector<FilmSpec> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence())
    throw ValueError{
        "expected a list of films (maps such as {name: film, panels: [{view: {view: top}}]}), got " + kind_of(n), n};
  std::size_t i = 0;
  for (const auto& e : n) {
    FilmSpec film;
    const std::string fk = key + "[" + std::to_string(i++) + "]";
    bool has_panels = false;
    const bool map = read_map(
        L, e, fk, where, from_set, film_table(), "film", {"panels"}, film,
        [&](const std::string&, const YAML::Node& val, const Origin&, const Origin& vo) {
          has_panels = true;
          L.origins[fk + ".panels"] = vo;
          if (!val.IsSequence() || val.size() == 0) {
            L.error(vo, fk + ".panels",
                    "expected a non-empty list of panels such as [{view: {view: top}, label: top}, {chart: {column: "
                    "B_T}}], got " +
                        (val.IsSequence() ? std::string("an empty list") : kind_of(val)));
            ok = false;
            return;
          }
          std::size_t j = 0;
          for (const auto& pe : val) {
            FilmPanel fp;
            if (!read_film_panel(L, pe, fk + ".panels[" + std::to_string(j++) + "]", vo, from_set, fp)) ok = false;
            film.panels.push_back(fp);
          }
        });
    if (!map) {
      ok = false;
      continue;
    }
    if (!has_panels) {
      L.error(L.at(e, where, from_set), fk + ".panels", "missing (the views and charts the film shows)");
      ok = false;
    }
    out.push_back(film);
  }
  return out;
}

}  // namespace

// field.b / field.ramp -> points.
std::vector<FieldPoint> field_from_b(Loader& L, const Assign& a, bool& ok) {
  try {
    return {FieldPoint{0.0, read_real(a.value, Dim::field)}};
  } catch (const ValueError& ve) {
    L.error(ve.node.IsDefined() ? L.at(ve.node, a.value_at, a.from_set) : a.value_at, a.key, ve.message);
    ok = false;
    return {};
  }
}

std::vector<FieldPoint> field_from_ramp(Loader& L, const Assign& a, bool& ok) {
  const YAML::Node& v = a.value;
  if (!v.IsMap()) {
    L.error(L.at(v, a.value_at, a.from_set), a.key,
            "expected a map such as {rate: 30 G/s, to: 300 G, start: 0 s}, got " + kind_of(v));
    ok = false;
    return {};
  }
  std::map<std::string, double> got;
  for_each_pair(
      L, v, a.key + ".", a.value_at, a.from_set,
      [&](const std::string& field, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        const std::string dotted = a.key + "." + field;
        if (std::find(ramp_keys().begin(), ramp_keys().end(), field) == ramp_keys().end()) {
          L.error(ko, dotted,
                  unknown_word_message("ramp key (rate, to, start, from)", field, ramp_keys(), a.key + "."));
          ok = false;
          return;
        }
        const Dim d = field == "rate" ? Dim::field_rate : field == "start" ? Dim::time : Dim::field;
        try {
          got[field] = read_real(val, d);
        } catch (const ValueError& ve) {
          L.error(ve.node.IsDefined() ? L.at(ve.node, vo, a.from_set) : vo, dotted, ve.message);
          ok = false;
        }
      });
  for (const char* req : {"rate", "to"}) {
    if (!got.count(req) && ok) {
      L.error(a.value_at, a.key,
              std::string("missing `") + req + "` (a ramp is {rate: 30 G/s, to: 300 G, start: 0 s})");
      ok = false;
    }
  }
  if (!ok) return {};
  const double rate = got["rate"], to = got["to"];
  const double start = got.count("start") ? got["start"] : 0.0;
  const double from = got.count("from") ? got["from"] : 0.0;
  if (!(rate > 0.0)) {
    L.error(a.value_at, a.key + ".rate",
            "must be > 0 (the direction of the ramp is given by from and to), got " + show(rate, Dim::field_rate));
    ok = false;
    return {};
  }
  if (to == from) {
    L.error(a.value_at, a.key + ".to",
            "equals the starting field " + show(from, Dim::field) + "; use field.b for a constant field");
    ok = false;
    return {};
  }
  return {FieldPoint{start, from}, FieldPoint{start + std::fabs(to - from) / rate, to}};
}

template void apply_value(Loader&, const Key<Params>&, Params&, const YAML::Node&, const std::string&, const Origin&,
                          bool, const std::filesystem::path&);
template void apply_value(Loader&, const Key<ViewSpec>&, ViewSpec&, const YAML::Node&, const std::string&,
                          const Origin&, bool, const std::filesystem::path&);
template void apply_value(Loader&, const Key<PanelSpec>&, PanelSpec&, const YAML::Node&, const std::string&,
                          const Origin&, bool, const std::filesystem::path&);
template void apply_value(Loader&, const Key<PanelItem>&, PanelItem&, const YAML::Node&, const std::string&,
                          const Origin&, bool, const std::filesystem::path&);

void apply_calibration(Loader& L, const std::map<std::string, const Assign*>& final_of, Params& p) {
  const auto it = final_of.find("contact.calibration");
  if (it == final_of.end()) return;
  const Assign& a = *it->second;
  for (const char* k : {"contact.e_floor", "contact.floor_tilt_max"}) {
    if (final_of.count(k)) {
      L.error(a.key_at, a.key,
              std::string("give either contact.calibration or contact.e_floor and contact.floor_tilt_max (") + k +
                  " is also given)");
      L.failed.insert("contact.e_floor");
      return;
    }
  }
  const std::vector<Calibration> known = {calibrations::chain_branch, calibrations::printed};
  std::vector<std::string> names;
  for (const auto& c : known) names.emplace_back(c.name);
  try {
    const Calibration& c = known[static_cast<std::size_t>(read_choice(a.value, names))];
    p.contact.e_floor = c.e_floor;
    p.contact.floor_tilt_max = c.floor_tilt_max;
    L.origins["contact.e_floor"] = L.origins["contact.floor_tilt_max"] = a.value_at;
  } catch (const ValueError& ve) {
    L.error(ve.node.IsDefined() ? L.at(ve.node, a.value_at, a.from_set) : a.value_at, a.key, ve.message);
    L.failed.insert("contact.e_floor");
  }
}

}  // namespace magbeads::sim::scene_detail
