// The resolved scene: every key written with its exact value (resolved_yaml(), which the run
// keeps as scene.resolved.yaml and load_scene_text() reads back to the same Params), and two
// scenes compared, as Params (same_params()) or as resolved texts (resolved_differences(),
// which names the keys a --resume would change).  All three walk the key tables.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <type_traits>
#include <variant>

#include "sim/io/scene.hpp"
#include "sim/io/scene_keys.hpp"
#include "sim/io/scene_text.hpp"

namespace magbeads::sim {

using namespace scene_detail;

namespace {

// Writing: each value in YAML that reads back exactly.

// A string as a double-quoted YAML scalar, control characters escaped.
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

// A list of reals in flow form, each exact.
std::string reals_yaml(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exact(v[i]);
  return s + "]";
}

template <class S>
std::string value_yaml(const Key<S>& k, const S& cs, const std::string& indent);
std::string films_yaml(const std::vector<FilmSpec>& films, const std::string& indent);

std::string views_yaml(const std::vector<ViewSpec>& views, const std::string& indent) {
  if (views.empty()) return "[]";
  std::string s;
  for (const auto& v : views) {
    bool first = true;
    for (const auto& k : view_table()) {
      s += "\n" + indent + (first ? "- " : "  ") + k.name + ": " + value_yaml(k, v, indent + "    ");
      first = false;
    }
  }
  return s;
}

// Every key of table as "key: value" lines at indent, the first after `first` ("- " for a
// list entry).
template <class S>
std::string map_yaml(const std::vector<Key<S>>& table, const S& obj, const std::string& indent,
                     const std::string& first) {
  std::string s;
  bool at_first = true;
  for (const auto& k : table) {
    s += "\n" + indent + (at_first ? first : std::string(first.size(), ' ')) + k.name + ": " +
         value_yaml(k, obj, indent + std::string(first.size(), ' ') + "  ");
    at_first = false;
  }
  return s;
}

std::string films_yaml(const std::vector<FilmSpec>& films, const std::string& indent) {
  if (films.empty()) return "[]";
  std::string s;
  for (const auto& f : films) {
    s += map_yaml(film_table(), f, indent, "- ");
    s += "\n" + indent + "  panels:";
    const std::string pi = indent + "    ";
    for (const auto& fp : f.panels) {
      s += map_yaml(film_panel_table(), fp, pi, "- ");
      if (fp.kind == FilmPanel::Kind::view)
        s += "\n" + pi + "  view:" + map_yaml(view_table(), fp.view, pi + "    ", "");
      else
        s += "\n" + pi + "  chart:" + map_yaml(chart_table(), fp.chart, pi + "    ", "");
    }
  }
  return s;
}

template <class S>
std::string value_yaml(const Key<S>& k, const S& cs, const std::string& indent) {
  S& s = const_cast<S&>(cs);  // accessors hand out mutable references; we only read
  return std::visit(
      [&](auto&& ref) -> std::string {
        using R = std::decay_t<decltype(ref)>;
        if constexpr (std::is_same_v<R, Acc<S, double>>) {
          return exact(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, bool>>) {
          return ref(s) ? "true" : "false";
        } else if constexpr (std::is_same_v<R, Acc<S, int>>) {
          return std::to_string(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, std::uint64_t>>) {
          return std::to_string(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, std::string>>) {
          return quote(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, std::vector<double>>>) {
          return reals_yaml(ref(s));
        } else if constexpr (std::is_same_v<R, Choice<S>>) {
          const int i = ref.get(s);
          return i >= 0 && i < static_cast<int>(ref.names.size()) ? ref.names[i] : "\"?\"";
        } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FieldPoint>>>) {
          std::string out = "[";
          const auto& pts = ref(s);
          for (std::size_t i = 0; i < pts.size(); ++i)
            out += (i ? ", [" : "[") + exact(pts[i].t) + ", " + exact(pts[i].b) + "]";
          return out + "]";
        } else if constexpr (std::is_same_v<R, Acc<S, std::vector<ViewSpec>>>) {
          return views_yaml(ref(s), indent);
        } else {
          return films_yaml(ref(s), indent);
        }
      },
      k.ref);
}

// Comparing: every key of the table; views by the view table, films by theirs.

template <class S>
bool same_by_table(const std::vector<Key<S>>& table, const S& ca, const S& cb) {
  S& a = const_cast<S&>(ca);
  S& b = const_cast<S&>(cb);
  for (const auto& k : table) {
    const bool eq = std::visit(
        [&](auto&& ref) -> bool {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, Choice<S>>) {
            return ref.get(a) == ref.get(b);
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FieldPoint>>>) {
            const auto &x = ref(a), &y = ref(b);
            if (x.size() != y.size()) return false;
            for (std::size_t i = 0; i < x.size(); ++i)
              if (x[i].t != y[i].t || x[i].b != y[i].b) return false;
            return true;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<ViewSpec>>>) {
            const auto &x = ref(a), &y = ref(b);
            if (x.size() != y.size()) return false;
            for (std::size_t i = 0; i < x.size(); ++i)
              if (!same_by_table(view_table(), x[i], y[i]) || x[i].side_axis != y[i].side_axis) return false;
            return true;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FilmSpec>>>) {
            const auto &x = ref(a), &y = ref(b);
            if (x.size() != y.size()) return false;
            for (std::size_t i = 0; i < x.size(); ++i) {
              if (!same_by_table(film_table(), x[i], y[i]) || x[i].panels.size() != y[i].panels.size()) return false;
              for (std::size_t j = 0; j < x[i].panels.size(); ++j) {
                const FilmPanel &u = x[i].panels[j], &w = y[i].panels[j];
                if (u.kind != w.kind || !same_by_table(film_panel_table(), u, w)) return false;
                if (u.kind == FilmPanel::Kind::view &&
                    (!same_by_table(view_table(), u.view, w.view) || u.view.side_axis != w.view.side_axis))
                  return false;
                if (u.kind == FilmPanel::Kind::chart && !same_by_table(chart_table(), u.chart, w.chart)) return false;
              }
            }
            return true;
          } else {
            return ref(a) == ref(b);
          }
        },
        k.ref);
    if (!eq) return false;
  }
  return true;
}

}  // namespace

bool same_params(const Params& a, const Params& b) { return same_by_table(params_table(), a, b); }

std::string resolved_yaml(const Params& p) {
  std::string out = "# magbeads resolved scene: every key, SI units\n";
  std::string section;
  for (const auto& k : params_table()) {
    const auto dot = k.name.find('.');
    const std::string sec = k.name.substr(0, dot);
    if (sec != section) {
      out += sec + ":\n";
      section = sec;
    }
    out += "  " + k.name.substr(dot + 1) + ": " + value_yaml(k, p, "    ") + "\n";
  }
  return out;
}

namespace {
// A resolved scene as (dotted key, value text) in file order: a section line "sec:", then one
// "  key: value" line per key, continued by deeper-indented lines (views).
std::vector<std::pair<std::string, std::string>> resolved_entries(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] != ' ') {
      section = line.substr(0, line.find(':'));
    } else if (line.rfind("    ", 0) == 0 && !out.empty()) {
      out.back().second += "\n" + line;
    } else {
      const std::size_t b = line.find_first_not_of(' '), c = line.find(':', b);
      if (b == std::string::npos || c == std::string::npos) continue;
      const std::size_t v = line.find_first_not_of(' ', c + 1);
      out.emplace_back(section + "." + line.substr(b, c - b), v == std::string::npos ? "" : line.substr(v));
    }
  }
  return out;
}
}  // namespace

std::vector<ResolvedDifference> resolved_differences(const std::string& a, const std::string& b,
                                                     const std::vector<std::string>& ignore) {
  const auto ea = resolved_entries(a), eb = resolved_entries(b);
  auto value_in = [](const std::vector<std::pair<std::string, std::string>>& e, const std::string& key) {
    for (const auto& [k, v] : e)
      if (k == key) return std::optional<std::string>(v);
    return std::optional<std::string>();
  };
  auto shown = [](const std::optional<std::string>& v) {
    if (!v) return std::string("absent");
    std::string s = *v;
    for (char& ch : s)
      if (ch == '\n') ch = ' ';
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
  };
  std::vector<ResolvedDifference> out;
  std::set<std::string> seen;
  for (const auto* e : {&ea, &eb})
    for (const auto& entry : *e) {
      const std::string& key = entry.first;
      if (!seen.insert(key).second || std::find(ignore.begin(), ignore.end(), key) != ignore.end()) continue;
      const auto va = value_in(ea, key), vb = value_in(eb, key);
      if (va != vb) out.push_back(ResolvedDifference{key, shown(va), shown(vb)});
    }
  return out;
}

}  // namespace magbeads::sim
