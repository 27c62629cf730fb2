// Extended-XYZ snapshots (the format of ASE and OVITO).
//
// Line 1: N.  Line 2: key=value pairs, e.g.
//   Lattice="Lx 0 0 0 Ly 0 0 0 h" Origin="0 0 z_cell"
//   Properties=species:S:1:pos:R:3:velo:R:3:omega:R:3:force:R:3:domain:I:1
//   Time=t B=b diameter=a pbc="T T F"
// then N lines "Fe x y z ...".  Numbers are the shortest exact form (std::to_chars), so reading back is exact.
#include "sim/io/snapshot.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "sim/io/file_io.hpp"

namespace magbeads::sim {

namespace {

// Shortest text that reads back as exactly v (std::to_chars), i.e. what "%.17g" guarantees, shorter.
void put(std::string& out, double v) {
  char buf[40];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}

// True when every value is an integer that a double holds exactly (-0 is not: "-0" would read back as 0).
bool is_integer_column(const std::vector<double>& v) {
  for (double x : v) {
    if (x != std::trunc(x) || !(std::fabs(x) < 9007199254740992.0)) return false;  // also NaN
    if (x == 0.0 && std::signbit(x)) return false;
  }
  return true;
}

bool valid_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

bool reserved(const std::string& s) {
  for (const char* r : {"species", "pos", "velo", "omega", "force", "forces"})
    if (s == r) return true;
  return false;
}

}  // namespace

std::string format_xyz(const Snapshot& s) {
  const std::size_t n = s.pos.size();
  auto check = [&](std::size_t got, const std::string& what) {
    if (got != 0 && got != n)
      throw std::invalid_argument("format_xyz: " + what + " has " + std::to_string(got) + " entries for " +
                                  std::to_string(n) + " beads");
  };
  check(s.vel.size(), "vel");
  check(s.omega.size(), "omega");
  check(s.force.size(), "force");
  for (const auto& [name, col] : s.fields) {
    if (!valid_name(name) || reserved(name))
      throw std::invalid_argument("format_xyz: \"" + name + "\" cannot be a column name");
    if (col.size() != n)
      throw std::invalid_argument("format_xyz: field " + name + " has " + std::to_string(col.size()) + " entries for " +
                                  std::to_string(n) + " beads");
  }

  std::string out;
  out.reserve(64 + n * 128);
  out += std::to_string(n);
  out += '\n';
  if (s.lx != 0.0 || s.ly != 0.0 || s.h != 0.0) {
    out += "Lattice=\"";
    put(out, s.lx);
    out += " 0 0 0 ";
    put(out, s.ly);
    out += " 0 0 0 ";
    put(out, s.h);
    out += "\" ";
  }
  out += "Origin=\"0 0 ";
  put(out, s.z_cell);
  out += "\" Properties=species:S:1:pos:R:3";
  if (!s.vel.empty()) out += ":velo:R:3";
  if (!s.omega.empty()) out += ":omega:R:3";
  if (!s.force.empty()) out += ":force:R:3";
  std::vector<const std::vector<double>*> cols;
  for (const auto& [name, col] : s.fields) {
    out += ":" + name + (is_integer_column(col) ? ":I:1" : ":R:1");
    cols.push_back(&col);
  }
  out += " Time=";
  put(out, s.time);
  out += " B=";
  put(out, s.b);
  out += " diameter=";
  put(out, s.diameter);
  out += s.periodic ? " pbc=\"T T F\"\n" : " pbc=\"F F F\"\n";

  auto put3 = [&](const std::array<double, 3>& v) {
    for (double x : v) {
      out += ' ';
      put(out, x);
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    out += "Fe";
    put3(s.pos[i]);
    if (!s.vel.empty()) put3(s.vel[i]);
    if (!s.omega.empty()) put3(s.omega[i]);
    if (!s.force.empty()) put3(s.force[i]);
    for (const auto* c : cols) {
      out += ' ';
      put(out, (*c)[i]);
    }
    out += '\n';
  }
  return out;
}

void write_xyz(const std::string& path, const Snapshot& s) { write_file_atomic(path, format_xyz(s)); }

namespace {

struct Reader {
  const std::string& name;
  [[noreturn]] void fail(std::size_t line, const std::string& msg) const {
    throw XyzError(name + ":" + std::to_string(line) + ": " + msg);
  }
};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

// Parses a number; false if it is not one.
bool to_double(std::string_view t, double& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    // Subnormal underflow is fine; overflow is not representable.
    v = std::strtod(std::string(t).c_str(), nullptr);
    return ptr == t.data() + t.size();
  }
  return ec == std::errc() && ptr == t.data() + t.size();
}

// key=value pairs of the comment line; values may be "quoted" (with \" escapes).
std::vector<std::pair<std::string, std::string>> parse_comment(std::string_view s, const Reader& r, std::size_t line) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i >= s.size()) break;
    const std::size_t kb = i;
    while (i < s.size() && s[i] != '=' && s[i] != ' ' && s[i] != '\t') ++i;
    std::string key(s.substr(kb, i - kb));
    std::string value;
    if (i < s.size() && s[i] == '=') {
      ++i;
      if (i < s.size() && (s[i] == '"' || s[i] == '{')) {
        const char close = s[i] == '"' ? '"' : '}';
        ++i;
        bool closed = false;
        while (i < s.size()) {
          if (close == '"' && s[i] == '\\' && i + 1 < s.size()) {
            value += s[i + 1];
            i += 2;
            continue;
          }
          if (s[i] == close) {
            closed = true;
            ++i;
            break;
          }
          value += s[i++];
        }
        if (!closed) r.fail(line, "unterminated quoted value of " + key);
      } else {
        const std::size_t vb = i;
        while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
        value = std::string(s.substr(vb, i - vb));
      }
    } else {
      value = "T";  // a bare key is a true flag
    }
    out.emplace_back(std::move(key), std::move(value));
  }
  return out;
}

std::vector<double> numbers(const std::string& v, const std::string& key, const Reader& r, std::size_t line) {
  std::vector<double> out;
  for (auto t : split_ws(v)) {
    double x = 0;
    if (!to_double(t, x)) r.fail(line, key + ": \"" + std::string(t) + "\" is not a number");
    if (!std::isfinite(x)) r.fail(line, key + " is not finite (" + std::string(t) + ")");
    out.push_back(x);
  }
  return out;
}

double one_number(const std::string& v, const std::string& key, const Reader& r, std::size_t line) {
  const auto x = numbers(v, key, r, line);
  if (x.size() != 1) r.fail(line, key + ": expected one number, got \"" + v + "\"");
  return x[0];
}

bool truthy(std::string_view t) {
  const std::string l = lower(t);
  return l == "t" || l == "true" || l == "1";
}

struct Column {
  std::string name;
  char type;
  int count;
  std::size_t first;  // index of its first token on a bead line
};

// The lines of the text (\n or \r\n); lines[k] is line k + 1.
std::vector<std::string_view> split_lines(const std::string& text) {
  std::vector<std::string_view> lines;
  std::string_view all(text);
  std::size_t b = 0;
  while (b < all.size()) {
    std::size_t e = all.find('\n', b);
    if (e == std::string_view::npos) e = all.size();
    std::string_view l = all.substr(b, e - b);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    lines.push_back(l);
    b = e + 1;
  }
  return lines;
}

// Line 1: N.
std::size_t read_bead_count(std::string_view line, const Reader& r) {
  const auto t1 = split_ws(line);
  std::size_t n = 0;
  if (t1.size() != 1) r.fail(1, "expected the number of beads, got \"" + std::string(line) + "\"");
  auto [ptr, ec] = std::from_chars(t1[0].data(), t1[0].data() + t1[0].size(), n);
  if (ec != std::errc() || ptr != t1[0].data() + t1[0].size())
    r.fail(1, "expected the number of beads, got \"" + std::string(t1[0]) + "\"");
  return n;
}

void read_lattice(const std::string& value, Snapshot& s, const Reader& r) {
  const auto v = numbers(value, "Lattice", r, 2);
  if (v.size() != 9) r.fail(2, "Lattice: expected 9 numbers, got " + std::to_string(v.size()));
  if (v[1] != 0 || v[2] != 0 || v[3] != 0 || v[5] != 0 || v[6] != 0 || v[7] != 0)
    r.fail(2, "Lattice: only an orthogonal cell (diagonal lattice) is supported");
  s.lx = v[0];
  s.ly = v[4];
  s.h = v[8];
}

// Line 2: key=value pairs into s; returns the Properties value (pos only when absent).
std::string read_comment_line(std::string_view line, Snapshot& s, const Reader& r) {
  std::string properties = "species:S:1:pos:R:3";
  for (const auto& [key, value] : parse_comment(line, r, 2)) {
    const std::string k = lower(key);
    if (k == "lattice") {
      read_lattice(value, s, r);
    } else if (k == "origin") {
      const auto v = numbers(value, "Origin", r, 2);
      if (v.size() != 3) r.fail(2, "Origin: expected 3 numbers, got " + std::to_string(v.size()));
      s.z_cell = v[2];
    } else if (k == "properties") {
      properties = value;
    } else if (k == "time") {
      s.time = one_number(value, "Time", r, 2);
    } else if (key == "B" || key == "b") {
      s.b = one_number(value, "B", r, 2);
    } else if (k == "diameter") {
      s.diameter = one_number(value, "diameter", r, 2);
    } else if (k == "pbc") {
      const auto v = split_ws(value);
      if (v.size() != 3) r.fail(2, "pbc: expected three flags such as \"T T F\", got \"" + value + "\"");
      s.periodic = truthy(v[0]) && truthy(v[1]);
    }
  }
  return properties;
}

std::vector<std::string> split_colons(const std::string& s) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : s) {
    if (c == ':') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

// One name:type:count triple, its first token at `first`.
Column read_column(const std::string& name, const std::string& type, const std::string& count, std::size_t first,
                   const Reader& r) {
  Column c;
  c.name = name;
  if (type.size() != 1 || std::string("SRIL").find(type[0]) == std::string::npos)
    r.fail(2, "Properties: column " + c.name + " has unknown type \"" + type + "\" (expected S, R, I or L)");
  c.type = type[0];
  int cnt = 0;
  auto [ptr, ec] = std::from_chars(count.data(), count.data() + count.size(), cnt);
  if (ec != std::errc() || ptr != count.data() + count.size() || cnt < 1)
    r.fail(2, "Properties: column " + c.name + " has a bad count \"" + count + "\"");
  c.count = cnt;
  c.first = first;
  return c;
}

// Properties: name:type:count triples; width is the number of tokens on a bead line.
std::vector<Column> read_properties(const std::string& properties, const Reader& r, std::size_t& width) {
  std::vector<Column> cols;
  width = 0;
  const std::vector<std::string> parts = split_colons(properties);
  if (parts.size() % 3 != 0) r.fail(2, "Properties: expected name:type:count triples, got \"" + properties + "\"");
  for (std::size_t i = 0; i < parts.size(); i += 3) {
    Column c = read_column(parts[i], parts[i + 1], parts[i + 2], width, r);
    width += static_cast<std::size_t>(c.count);
    for (const auto& o : cols)
      if (o.name == c.name) r.fail(2, "Properties: column " + c.name + " is given twice");
    cols.push_back(c);
  }
  return cols;
}

// The columns a Snapshot keeps (pointers into the Properties' columns).
struct Columns {
  const Column* pos = nullptr;
  const Column* velo = nullptr;
  const Column* omega = nullptr;
  const Column* force = nullptr;
  std::vector<const Column*> extra;
};

Columns kept_columns(const std::vector<Column>& cols, const Reader& r) {
  Columns k;
  for (const auto& c : cols) {
    auto vec3 = [&](const Column*& slot) {
      if (c.type != 'R' || c.count != 3) r.fail(2, "Properties: " + c.name + " must be R:3");
      slot = &c;
    };
    if (c.name == "pos")
      vec3(k.pos);
    else if (c.name == "velo" || c.name == "vel" || c.name == "velocities")
      vec3(k.velo);
    else if (c.name == "omega")
      vec3(k.omega);
    else if (c.name == "force" || c.name == "forces")
      vec3(k.force);
    else if ((c.type == 'R' || c.type == 'I') && c.count == 1 && valid_name(c.name) && !reserved(c.name))
      k.extra.push_back(&c);
    // Other columns (species, strings, flags, vectors, names format_xyz could not write
    // back) are skipped.
  }
  if (!k.pos) r.fail(2, "Properties has no pos:R:3 column");
  return k;
}

void allocate_columns(Snapshot& s, const Columns& k, std::size_t n) {
  s.pos.resize(n);
  if (k.velo) s.vel.resize(n);
  if (k.omega) s.omega.resize(n);
  if (k.force) s.force.resize(n);
  for (const auto* c : k.extra) s.fields[c->name].resize(n);
}

// Token k of column c on bead line ln: a finite number, an integer in an I column.
double read_value(const std::vector<std::string_view>& tok, const Column& c, int k, const Reader& r, std::size_t ln) {
  const std::size_t j = c.first + static_cast<std::size_t>(k);
  double x = 0;
  if (!to_double(tok[j], x))
    r.fail(ln,
           "column " + std::to_string(j + 1) + " (" + c.name + "): \"" + std::string(tok[j]) + "\" is not a number");
  if (!std::isfinite(x))
    r.fail(ln, "column " + std::to_string(j + 1) + " (" + c.name + ") is not finite (" + std::string(tok[j]) + ")");
  if (c.type == 'I' && x != std::trunc(x))
    r.fail(ln,
           "column " + std::to_string(j + 1) + " (" + c.name + "): \"" + std::string(tok[j]) + "\" is not an integer");
  return x;
}

// Bead i of n from its line (line i + 3 of the file).
void read_bead(const std::vector<std::string_view>& lines, std::size_t i, std::size_t n, std::size_t width,
               const Columns& k, Snapshot& s, const Reader& r) {
  const std::size_t ln = i + 3;  // 1-based line number of bead i
  if (i + 2 >= lines.size())
    r.fail(ln, "truncated: expected " + std::to_string(n) + " bead lines, got " + std::to_string(i));
  const auto tok = split_ws(lines[i + 2]);
  if (tok.empty())
    r.fail(ln, "blank line where bead " + std::to_string(i + 1) + " of " + std::to_string(n) + " was expected");
  if (tok.size() != width)
    r.fail(ln, "expected " + std::to_string(width) + " columns, got " + std::to_string(tok.size()));
  auto get3 = [&](const Column& c, std::array<double, 3>& v) {
    for (int m = 0; m < 3; ++m) v[static_cast<std::size_t>(m)] = read_value(tok, c, m, r, ln);
  };
  get3(*k.pos, s.pos[i]);
  if (k.velo) get3(*k.velo, s.vel[i]);
  if (k.omega) get3(*k.omega, s.omega[i]);
  if (k.force) get3(*k.force, s.force[i]);
  for (const auto* c : k.extra) s.fields[c->name][i] = read_value(tok, *c, 0, r, ln);
}

}  // namespace

Snapshot parse_xyz(const std::string& text, const std::string& name) {
  const Reader r{name};
  const std::vector<std::string_view> lines = split_lines(text);
  if (lines.empty()) r.fail(1, "empty file, expected the number of beads");
  const std::size_t n = read_bead_count(lines[0], r);
  if (lines.size() < 2) r.fail(2, "truncated: the comment line (Properties, Lattice, ...) is missing");

  Snapshot s;
  const std::string properties = read_comment_line(lines[1], s, r);
  std::size_t width = 0;
  const std::vector<Column> cols = read_properties(properties, r, width);
  const Columns kept = kept_columns(cols, r);
  // A count beyond the lines present is a truncated file, found before any allocation
  // (a mistyped "1000000000000" must not ask for terabytes).
  if (n > lines.size() - 2)
    r.fail(lines.size() + 1,
           "truncated: expected " + std::to_string(n) + " bead lines, got " + std::to_string(lines.size() - 2));

  allocate_columns(s, kept, n);
  for (std::size_t i = 0; i < n; ++i) read_bead(lines, i, n, width, kept, s, r);
  return s;
}

Snapshot read_xyz(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const IoError& e) {
    throw XyzError(path + ":0: cannot " + e.op + " the snapshot: " + e.reason());
  }
  return parse_xyz(text, path);
}

}  // namespace magbeads::sim
