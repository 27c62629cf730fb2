// Physical quantities in scene files: "1.8 mm", "300 G", "30 G/s", or a plain SI number.
#pragma once

#include <stdexcept>
#include <string>

namespace magbeads::sim {

/// Physical dimension of a scene quantity; each has one SI unit (the unit of a plain number).
enum class Dim {
  none,        ///< dimensionless [1]
  length,      ///< [m]
  time,        ///< [s]
  frequency,   ///< [Hz]
  field,       ///< magnetic field [T]
  field_rate,  ///< [T/s]
  stiffness,   ///< [N/m]
  viscous,     ///< [N s/m] = [kg/s]
  density,     ///< [kg/m^3]
  speed,       ///< [m/s]
  accel,       ///< [m/s^2]
  angle,       ///< [rad]
  mass,        ///< [kg]
};

/// A quantity that cannot be read: unknown unit, wrong dimension, not a number, NaN/Inf.
struct UnitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Human name of a dimension ("length", "field rate", "dimensionless").
std::string dim_name(Dim d);
/// SI unit symbol of a dimension ("m", "T/s", "" for dimensionless).
std::string si_unit(Dim d);
/// A typical value of a dimension as a scene would write it ("1.5 mm", "300 G", "0.5"), for messages.
std::string dim_example(Dim d);

/// Parses "number", "number unit" or "numberunit" into the SI value of dimension dim.
/// A plain number is taken as SI.  Units: length m mm um µm nm cm; time s ms us µs ns min;
/// frequency Hz kHz; field T mT G kG; field rate T/s mT/s G/s kG/s; stiffness N/m;
/// viscous "N s/m" N*s/m Ns/m kg/s; density kg/m^3 g/cm^3; speed m/s mm/s cm/s;
/// accel m/s^2; angle rad mrad deg; mass kg g mg.  Dimensionless quantities take no unit.
/// Throws UnitError, e.g. `"30 G/s" has dimension field rate, expected length`,
/// `unknown unit "furlong"`, or for NaN/Inf (also YAML's .nan, .inf).
double parse_quantity(const std::string& text, Dim dim);

/// A parsed quantity whose dimension was not known in advance.
struct Quantity {
  double value = 0.0;     ///< SI value
  Dim dim = Dim::none;    ///< dimension of the unit given; Dim::none for a plain number
  bool has_unit = false;  ///< false for a plain number (whose dimension is then unknown)
};
/// Parses "number [unit]" of any dimension (same units and errors as parse_quantity).
Quantity parse_quantity_any(const std::string& text);

}  // namespace magbeads::sim
