#include "sim/io/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>

namespace magbeads::sim {

namespace {

struct Unit {
  std::string_view symbol;
  Dim dim;
  int exp10;            // SI value of one unit = 10^exp10 * factor
  double factor = 1.0;  // the non-decimal part (60 for min, pi/180 for deg)
};

constexpr double kPi = 3.14159265358979323846;

// Every accepted unit spelling.  "µ" is accepted both as U+00B5 (micro sign) and U+03BC (Greek mu).
constexpr std::array kUnits{
    Unit{"m", Dim::length, 0},
    Unit{"cm", Dim::length, -2},
    Unit{"mm", Dim::length, -3},
    Unit{"um", Dim::length, -6},
    Unit{"\u00b5m", Dim::length, -6},
    Unit{"\u03bcm", Dim::length, -6},
    Unit{"nm", Dim::length, -9},
    Unit{"s", Dim::time, 0},
    Unit{"ms", Dim::time, -3},
    Unit{"us", Dim::time, -6},
    Unit{"\u00b5s", Dim::time, -6},
    Unit{"\u03bcs", Dim::time, -6},
    Unit{"ns", Dim::time, -9},
    Unit{"min", Dim::time, 0, 60.0},
    Unit{"Hz", Dim::frequency, 0},
    Unit{"kHz", Dim::frequency, 3},
    Unit{"T", Dim::field, 0},
    Unit{"mT", Dim::field, -3},
    Unit{"G", Dim::field, -4},
    Unit{"kG", Dim::field, -1},
    Unit{"T/s", Dim::field_rate, 0},
    Unit{"mT/s", Dim::field_rate, -3},
    Unit{"G/s", Dim::field_rate, -4},
    Unit{"kG/s", Dim::field_rate, -1},
    Unit{"N/m", Dim::stiffness, 0},
    Unit{"N s/m", Dim::viscous, 0},
    Unit{"N*s/m", Dim::viscous, 0},
    Unit{"Ns/m", Dim::viscous, 0},
    Unit{"N\u00b7s/m", Dim::viscous, 0},
    Unit{"kg/s", Dim::viscous, 0},
    Unit{"kg/m^3", Dim::density, 0},
    Unit{"kg/m3", Dim::density, 0},
    Unit{"kg/m\u00b3", Dim::density, 0},
    Unit{"g/cm^3", Dim::density, 3},
    Unit{"g/cm3", Dim::density, 3},
    Unit{"g/cm\u00b3", Dim::density, 3},
    Unit{"m/s", Dim::speed, 0},
    Unit{"cm/s", Dim::speed, -2},
    Unit{"mm/s", Dim::speed, -3},
    Unit{"m/s^2", Dim::accel, 0},
    Unit{"m/s2", Dim::accel, 0},
    Unit{"m/s\u00b2", Dim::accel, 0},
    Unit{"rad", Dim::angle, 0},
    Unit{"mrad", Dim::angle, -3},
    Unit{"deg", Dim::angle, 0, kPi / 180.0},
    Unit{"\u00b0", Dim::angle, 0, kPi / 180.0},
    Unit{"kg", Dim::mass, 0},
    Unit{"g", Dim::mass, -3},
    Unit{"mg", Dim::mass, -6},
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Collapses runs of blanks inside a unit to one space ("N  s/m" -> "N s/m").
std::string normalise_unit(std::string_view u) {
  std::string out;
  bool blank = false;
  for (char c : u) {
    if (is_space(c)) {
      blank = true;
      continue;
    }
    if (blank && !out.empty()) out += ' ';
    blank = false;
    out += c;
  }
  return out;
}

bool is_nonfinite_word(std::string_view s) {
  // YAML 1.1/1.2 spellings (.nan, .inf, -.Inf, ...) and C spellings (nan, inf, infinity).
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  if (!s.empty() && s.front() == '.') s.remove_prefix(1);
  std::string low;
  for (char c : s) low += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return low == "nan" || low == "inf" || low == "infinity";
}

}  // namespace

std::string dim_name(Dim d) {
  switch (d) {
    case Dim::none: return "dimensionless";
    case Dim::length: return "length";
    case Dim::time: return "time";
    case Dim::frequency: return "frequency";
    case Dim::field: return "field";
    case Dim::field_rate: return "field rate";
    case Dim::stiffness: return "stiffness";
    case Dim::viscous: return "viscous damping";
    case Dim::density: return "density";
    case Dim::speed: return "speed";
    case Dim::accel: return "acceleration";
    case Dim::angle: return "angle";
    case Dim::mass: return "mass";
  }
  return "?";
}

std::string si_unit(Dim d) {
  switch (d) {
    case Dim::none: return "";
    case Dim::length: return "m";
    case Dim::time: return "s";
    case Dim::frequency: return "Hz";
    case Dim::field: return "T";
    case Dim::field_rate: return "T/s";
    case Dim::stiffness: return "N/m";
    case Dim::viscous: return "N s/m";
    case Dim::density: return "kg/m^3";
    case Dim::speed: return "m/s";
    case Dim::accel: return "m/s^2";
    case Dim::angle: return "rad";
    case Dim::mass: return "kg";
  }
  return "?";
}

namespace {

// Parses text; dim is the expected dimension, or nullptr for any (then *found receives it).
Quantity parse_impl(const std::string& text, const Dim* expected) {
  const Dim dim = expected ? *expected : Dim::none;
  const std::string_view s = trim(text);
  const std::string quoted = "\"" + text + "\"";
  if (s.empty()) throw UnitError("empty value, expected a " + dim_name(dim) + " quantity");
  if (is_nonfinite_word(s)) throw UnitError(quoted + " is not a finite number (NaN and Inf are not allowed)");

  // The number: from_chars does not take a leading '+', so skip it by hand.
  std::string_view num = s;
  if (num.front() == '+') {
    num.remove_prefix(1);
    if (!num.empty() && (num.front() == '-' || num.front() == '+')) throw UnitError(quoted + " is not a number");
  }
  double value = 0.0;
  const char* first = num.data();
  const char* last = num.data() + num.size();
  auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) throw UnitError(quoted + " is out of the range of a double");
  if (ec != std::errc() || ptr == first) {
    if (!expected) throw UnitError(quoted + " is not a number");
    throw UnitError(quoted + " is not a number (expected " +
                    (dim == Dim::none ? std::string("a dimensionless number such as 0.5")
                                      : "a " + dim_name(dim) + " such as " + dim_example(dim)) +
                    ")");
  }
  // from_chars accepts "nan"/"inf" themselves; the word check above catches the usual forms,
  // this catches the rest ("nan(1)").
  if (!std::isfinite(value)) throw UnitError(quoted + " is not a finite number (NaN and Inf are not allowed)");

  const std::string unit = normalise_unit(std::string_view(ptr, static_cast<std::size_t>(last - ptr)));
  if (unit.empty()) return Quantity{value, dim, false};  // plain number: SI

  const Unit* found = nullptr;
  for (const auto& u : kUnits) {
    if (u.symbol == unit) {
      found = &u;
      break;
    }
  }
  if (!found) {
    if (!expected) throw UnitError("unknown unit \"" + unit + "\" in " + quoted);
    if (dim == Dim::none)
      throw UnitError(quoted + ": unknown unit \"" + unit + "\" (a dimensionless quantity takes no unit)");
    throw UnitError("unknown unit \"" + unit + "\" in " + quoted + " (expected a " + dim_name(dim) +
                    (si_unit(dim).empty() ? "" : ", SI unit " + si_unit(dim)) + ")");
  }
  if (expected && found->dim != dim) {
    throw UnitError(quoted + " has dimension " + dim_name(found->dim) + ", expected " + dim_name(dim));
  }
  // Decimal prefixes shift the exponent of the decimal text, so "300 G" is the double nearest
  // 0.03 (exactly the literal 0.03), not 300 * 1e-4 = 0.030000000000000002.
  double si = value;
  if (found->exp10 != 0) {
    const std::string_view digits(first, static_cast<std::size_t>(ptr - first));  // sign, mantissa, exponent
    const auto epos = digits.find_first_of("eE");
    long long e10 = 0;  // wider than int: "0e-2147483647 mm" must not overflow when shifted
    if (epos != std::string_view::npos) {
      const char* eb = digits.data() + epos + 1;
      if (*eb == '+') ++eb;
      std::from_chars(eb, digits.data() + digits.size(), e10);
    }
    const std::string shifted = std::string(digits.substr(0, epos)) + "e" + std::to_string(e10 + found->exp10);
    const auto res = std::from_chars(shifted.data(), shifted.data() + shifted.size(), si, std::chars_format::general);
    if (res.ec != std::errc()) throw UnitError(quoted + " is out of the range of a double");
  }
  si *= found->factor;
  if (!std::isfinite(si)) throw UnitError(quoted + " is out of the range of a double");
  return Quantity{si, found->dim, true};
}

}  // namespace

std::string dim_example(Dim d) {
  switch (d) {
    case Dim::none: return "0.5";
    case Dim::length: return "1.5 mm";
    case Dim::time: return "10 s";
    case Dim::frequency: return "300 Hz";
    case Dim::field: return "300 G";
    case Dim::field_rate: return "30 G/s";
    case Dim::stiffness: return "200 N/m";
    case Dim::viscous: return "1e6 N s/m";
    case Dim::density: return "7800 kg/m^3";
    case Dim::speed: return "0.1 m/s";
    case Dim::accel: return "9.81 m/s^2";
    case Dim::angle: return "2.5 deg";
    case Dim::mass: return "4 mg";
  }
  return "?";
}

double parse_quantity(const std::string& text, Dim dim) { return parse_impl(text, &dim).value; }

Quantity parse_quantity_any(const std::string& text) { return parse_impl(text, nullptr); }

}  // namespace magbeads::sim
