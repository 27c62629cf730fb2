// YAML text in, with the place of everything: the loader's state (Loader), the origin of
// every key and value (file, line, column), the checks a text passes before yaml-cpp reads
// it, the walk over a map's pairs, and the placing and ordering of diagnostics.
//
// Private to sim/io; with scene_values.hpp, the only headers that show yaml-cpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "sim/model/diagnostic.hpp"

namespace magbeads::sim::scene_detail {

struct Origin {
  std::string file;
  int line = 0;
  int col = 0;
};

/// A value that cannot be converted; node locates it (null node: the caller's origin).
struct ValueError {
  std::string message;
  YAML::Node node;
};

/// One assignment of a dotted key, from the file or from --set.
struct Assign {
  std::string key;
  YAML::Node value;
  Origin key_at;    ///< where the key is written
  Origin value_at;  ///< where the value is written
  bool from_set = false;
};

struct Loader {
  std::string name;                // scene name for diagnostics
  std::string doc = "a scene";     // what the file is, for messages
  std::filesystem::path base_dir;  // directory that relative paths of the file resolve against
  std::vector<Diagnostic> diags;
  std::map<std::string, Origin> origins;  // dotted key -> where its value came from
  std::set<std::string> failed;           // keys whose value could not be converted
  bool sweep_mode = false;                // the top-level sweep: section is read by load_sweep()

  void error(const Origin& o, const std::string& key, const std::string& msg) {
    diags.push_back(Diagnostic{o.file, o.line, o.col, key, msg});
  }

  // Origin of a node of the scene file (marks are 0-based), or fallback when it has none.
  Origin at(const YAML::Node& n, const Origin& fallback, bool from_set) const {
    if (from_set || !n.IsDefined() || n.IsNull()) return fallback;
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return fallback;
    return Origin{fallback.file, m.line + 1, m.column + 1};
  }
};

/// "a map", "a list", "nothing" or "a scalar": what a node is, for messages.
std::string kind_of(const YAML::Node& n);

// ---------------------------------------------------------------------------------------
// Walking maps: every pair, scalar keys only, duplicates reported

template <class Fn>
void for_each_pair(Loader& L, const YAML::Node& map, const std::string& prefix, const Origin& file_origin,
                   bool from_set, Fn&& fn) {
  std::map<std::string, int> seen;  // key -> first line
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node k = it->first;  // copies: operator-> returns a temporary proxy
    const YAML::Node v = it->second;
    const Origin ko = L.at(k, file_origin, from_set);
    if (!k.IsScalar()) {
      L.error(ko, prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1),
              "keys must be plain names, got " + kind_of(k));
      continue;
    }
    const std::string key = k.Scalar();
    auto [pos, fresh] = seen.emplace(key, ko.line);
    if (!fresh) {
      L.error(ko, prefix + key,
              "duplicate key" +
                  (pos->second > 0 ? " (first given on line " + std::to_string(pos->second) + ")" : std::string()) +
                  "; YAML keeps only one of them");
      continue;
    }
    Origin vo = L.at(v, ko, from_set);
    fn(key, k, v, ko, vo);
  }
}

/// Offset of the first byte that cannot be in a UTF-8 text file (NUL, C0 control other than
/// tab/newline/return, malformed sequence), or npos.
std::size_t first_binary_byte(const std::string& s);
/// 1-based line of the start of a second YAML document, or 0.
int second_document_line(const std::string& text);
/// True, with a diagnostic at the first bad byte, when text cannot be a YAML text file.
bool binary_text(Loader& L, const std::string& text);
/// Parses text into one YAML document; false (with a diagnostic at key) on failure.
bool parse_document(Loader& L, const std::string& text, const Origin& file_origin, const std::string& key,
                    bool from_set, YAML::Node& out);

/// Adds the problems that validation found to L, each at the origin of the key it names (or
/// of the nearest enclosing key); problems of a key whose value did not convert are left out.
void place_diagnostics(Loader& L, std::vector<Diagnostic> found);

/// The bytes of an input file; what names it in messages ("scene file", "panel spec").
/// Throws SceneError when it cannot be read.
std::string read_scene_file(const std::string& path, const std::string& what = "scene file");

}  // namespace magbeads::sim::scene_detail
