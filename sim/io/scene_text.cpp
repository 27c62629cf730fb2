// The words of messages (scene_text.hpp): numbers with their units, and did-you-mean.
#include "sim/io/scene_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/io/scene_keys.hpp"

namespace magbeads::sim::scene_detail {

// ---------------------------------------------------------------------------------------
// Number formatting

// Short human form with sig significant digits: 0.915, 3.2e-4, 5e-5, 2291.
std::string num(double v, int sig) {
  if (v == 0.0) return "0";
  if (!std::isfinite(v)) return std::isnan(v) ? "NaN" : (v > 0 ? "Inf" : "-Inf");
  char buf[64];
  if (v == std::trunc(v) && std::fabs(v) < 1e15) {  // integers in full: 16384, 2291
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  if (e >= -3 && e < 6) {
    std::snprintf(buf, sizeof buf, "%.*g", sig, v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.*e", sig - 1, v);
  std::string s = buf;
  const auto epos = s.find('e');
  std::string mant = s.substr(0, epos), ex = s.substr(epos + 1);
  if (mant.find('.') != std::string::npos) {
    while (mant.back() == '0') mant.pop_back();
    if (mant.back() == '.') mant.pop_back();
  }
  const bool neg = ex[0] == '-';
  std::size_t i = (ex[0] == '-' || ex[0] == '+') ? 1 : 0;
  while (i + 1 < ex.size() && ex[i] == '0') ++i;
  return mant + "e" + (neg ? "-" : "") + ex.substr(i);
}

// A value with its unit, in the unit a person would write (mm for beads, G for fields).
std::string show(double v, Dim d, int sig) {
  switch (d) {
    case Dim::length:
      if (std::fabs(v) < 0.1 && v != 0.0) return num(v * 1e3, sig) + " mm";
      return num(v, sig) + " m";
    case Dim::field:
      if (std::fabs(v) < 1.0 && v != 0.0) return num(v * 1e4, sig) + " G";
      return num(v, sig) + " T";
    case Dim::field_rate:
      if (std::fabs(v) < 1.0 && v != 0.0) return num(v * 1e4, sig) + " G/s";
      return num(v, sig) + " T/s";
    case Dim::none: return num(v, sig);
    default: return num(v, sig) + " " + si_unit(d);
  }
}

// Exact form for resolved_yaml: the shortest text that reads back as the same double
// (std::to_chars; as exact as "%.17g", without its noise: 0.06, not 0.059999999999999998).
std::string exact(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

// ---------------------------------------------------------------------------------------
// Did you mean

// "unknown key" message for a dotted key, with a suggestion: a close spelling of a field of
// the same section, else the same field name in another section (cell.mu -> contact.mu),
// else a close spelling of the whole dotted key (contct.mu -> contact.mu).
std::string unknown_key_message(const std::string& dotted) {
  std::string msg = "unknown key";
  const auto dot = dotted.find('.');
  const std::string sec = dot == std::string::npos ? "" : dotted.substr(0, dot);
  const std::string field = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
  std::optional<std::string> best;
  {
    std::size_t best_d = std::numeric_limits<std::size_t>::max();
    for (const auto& c : all_dotted()) {
      if (c.substr(0, c.find('.')) != sec) continue;
      const std::size_t d = edit_distance(field, c.substr(c.find('.') + 1));
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    if (best_d > std::max<std::size_t>(1, field.size() / 3)) best.reset();
  }
  if (!best)
    for (const auto& c : all_dotted())
      if (c.substr(c.find('.') + 1) == field) best = c;
  if (!best) best = did_you_mean(dotted, all_dotted());
  if (best) msg += "; did you mean `" + *best + "`?";
  return msg;
}

std::string unknown_word_message(const std::string& what, const std::string& word,
                                 const std::vector<std::string>& candidates, const std::string& prefix) {
  std::string msg = "unknown " + what;
  if (auto best = did_you_mean(word, candidates)) msg += "; did you mean `" + prefix + *best + "`?";
  return msg;
}

std::string one_of(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

}  // namespace magbeads::sim::scene_detail
