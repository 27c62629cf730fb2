// YAML text in, with origins (scene_yaml.hpp).
#include "sim/io/scene_yaml.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <tuple>

#include "sim/io/scene.hpp"

namespace magbeads::sim::scene_detail {

std::string kind_of(const YAML::Node& n) {
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  if (n.IsNull()) return "nothing";
  return "a scalar";
}

// ---------------------------------------------------------------------------------------
// Text checks

// Offset of the first byte that cannot be in a UTF-8 text file (NUL, C0 control other than
// tab/newline/return, malformed sequence), or npos.
std::size_t first_binary_byte(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') return i;
      if (c == 0x7f) return i;
      ++i;
      continue;
    }
    std::size_t len = 0;
    if ((c & 0xE0) == 0xC0 && c >= 0xC2)
      len = 2;
    else if ((c & 0xF0) == 0xE0)
      len = 3;
    else if ((c & 0xF8) == 0xF0 && c <= 0xF4)
      len = 4;
    else
      return i;
    if (i + len > s.size()) return i;
    for (std::size_t j = 1; j < len; ++j)
      if ((static_cast<unsigned char>(s[i + j]) & 0xC0) != 0x80) return i;
    i += len;
  }
  return std::string::npos;
}

namespace {

Origin origin_of_offset(const std::string& file, const std::string& s, std::size_t off) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < off && i < s.size(); ++i) {
    if (s[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return Origin{file, line, col};
}

// Calls f(line, text) for each line of text (1-based, without "\n" or "\r") until f
// returns true; returns that line, or 0 when f never did.
template <class F>
int find_line(const std::string& text, F f) {
  int line = 0;
  std::size_t b = 0;
  while (b <= text.size()) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    std::string_view l(text.data() + b, e - b);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    ++line;
    b = e + 1;
    if (f(l)) return line;
  }
  return 0;
}

}  // namespace

// 1-based line of the start of a second YAML document ("---" after content, or content
// after "..."), or 0.  Scanned by hand: yaml-cpp 0.7's LoadAll loops forever on some
// inputs (a lone ","), so only YAML::Load, which reads the first document, is used.
int second_document_line(const std::string& text) {
  bool content = false, ended = false;
  return find_line(text, [&](std::string_view l) {
    auto marker = [&](std::string_view m) {
      return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t');
    };
    if (marker("---")) {
      if (content || ended) return true;
      const auto rest = l.substr(3);
      const auto first = rest.find_first_not_of(" \t");
      if (first != std::string_view::npos && rest[first] != '#') content = true;
    } else if (marker("...")) {
      ended = true;
    } else {
      const auto first = l.find_first_not_of(" \t");
      const bool blank = first == std::string_view::npos || l[first] == '#';
      const bool directive = !content && !l.empty() && l[0] == '%';
      if (!blank && !directive) {
        if (ended) return true;
        content = true;
      }
    }
    return false;
  });
}

namespace {

// 1-based line and text (trimmed) of the first line that is not blank, a comment, a
// directive or a bare document marker; {0, ""} if there is none.
std::pair<int, std::string> first_content(const std::string& text) {
  std::string found;
  const int line = find_line(text, [&](std::string_view l) {
    const auto first = l.find_first_not_of(" \t");
    if (first == std::string_view::npos || l[first] == '#' || l[0] == '%') return false;
    std::string_view t = l.substr(first);
    const auto hash = t.find(" #");
    if (hash != std::string_view::npos) t = t.substr(0, hash);
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
    if (t == "---" || t == "...") return false;
    found = std::string(t);
    return true;
  });
  return {line, found};
}

}  // namespace

// Parses text into one YAML document; false (with a diagnostic) on failure.
bool parse_document(Loader& L, const std::string& text, const Origin& file_origin, const std::string& key,
                    bool from_set, YAML::Node& out) {
  if (const int second = second_document_line(text)) {
    Origin o = file_origin;
    if (!from_set) {
      o.line = second;
      o.col = 1;
    }
    L.error(o, key, "more than one YAML document (--- or ...); " + L.doc + " is one document");
    return false;
  }
  try {
    out = YAML::Load(text);
    if (out.IsNull()) {
      // yaml-cpp 0.7 returns an empty document, without an error, for text it cannot start
      // on (a stray "," or "]" at the top); only a file without content, or an explicit
      // null, is really empty.
      const auto [line, content] = first_content(text);
      static const std::set<std::string> nulls = {"~", "null", "Null", "NULL", "--- ~", "--- null"};
      if (line > 0 && !nulls.count(content)) {
        Origin o = file_origin;
        if (!from_set) {
          o.line = line;
          o.col = 1;
        }
        L.error(o, key, "YAML syntax error: cannot read a document starting with \"" + content.substr(0, 20) + "\"");
        return false;
      }
    }
    return true;
  } catch (const YAML::ParserException& e) {
    Origin o = file_origin;
    if (!from_set && e.mark.line >= 0) {
      o.line = e.mark.line + 1;
      o.col = e.mark.column + 1;
    }
    L.error(o, key, "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    L.error(file_origin, key, std::string("YAML error: ") + e.what());
  }
  return false;
}

namespace {

std::string strip_index(const std::string& key) {
  // "output.views[2].width" -> "output.views[2]" -> "output.views"; "field.points[1]" -> "field.points".
  const auto dot = key.rfind('.');
  const auto br = key.rfind('[');
  if (br != std::string::npos && (dot == std::string::npos || br > dot)) return key.substr(0, br);
  if (dot != std::string::npos && br != std::string::npos && dot > br) return key.substr(0, dot);
  return "";
}

}  // namespace

// Adds the problems that validation found to L, each at the origin of the key it names (or
// of the nearest enclosing key: output.views[0].width -> output.views[0] -> output.views);
// problems of a key whose value did not convert are left out, as that value kept its
// default and was reported already.
void place_diagnostics(Loader& L, std::vector<Diagnostic> found) {
  for (Diagnostic& d : found) {
    bool skip = false;
    for (std::string k = d.key; !k.empty(); k = strip_index(k))
      if (L.failed.count(k)) skip = true;
    if (skip) continue;
    Origin o{L.name, 0, 0};
    for (std::string k = d.key; !k.empty(); k = strip_index(k)) {
      if (auto it = L.origins.find(k); it != L.origins.end()) {
        o = it->second;
        break;
      }
    }
    d.file = o.file;
    d.line = o.line;
    d.col = o.col;
    L.diags.push_back(std::move(d));
  }
}

// True, with a diagnostic at the first bad byte, when text cannot be a YAML text file.
bool binary_text(Loader& L, const std::string& text) {
  const auto bad = first_binary_byte(text);
  if (bad == std::string::npos) return false;
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(text[bad]));
  L.error(origin_of_offset(L.name, text, bad), "",
          std::string("not a UTF-8 text file (byte ") + hex + "); " + L.doc + " is a YAML text file");
  return true;
}

// The bytes of an input file; what names it in messages ("scene file", "panel spec").
std::string read_scene_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError({Diagnostic{path, 0, 0, "", "is a directory, expected a " + what}});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError({Diagnostic{path, 0, 0, "", "cannot open the " + what + ": " + std::strerror(errno)}});
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw SceneError({Diagnostic{path, 0, 0, "", "cannot read the " + what}});
  return ss.str();
}

}  // namespace magbeads::sim::scene_detail
