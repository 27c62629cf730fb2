// Checkpoints: everything a run needs to continue exactly, in one checksummed file.
//
// Layout (little-endian, as the machine writes it): the magic "MBCKPT\0\0", a
// format version, the bead count, the State's arrays and scalars in a fixed
// order, the run's output cursors (with the analysis samples so far, version 5),
// and a CRC-32 (zlib) of all that precedes it.  A file with a wrong magic,
// version, size or checksum is refused whole.
//
// ByteWriter and ByteReader are the one codec of records: a record lists its fields once,
// in a template member `fields(f)` (or a free `visit_fields(record, f)` found by argument-
// dependent lookup) that calls f on each (numbers, vectors of numbers, vectors of records),
// and both directions go through that list, so a new field is one line.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "sim/model/state.hpp"

namespace magbeads::sim {

/// Where a run's outputs stood when the checkpoint was taken.
struct RunCursor {
  std::int64_t csv_bytes = 0;      ///< bytes of observables.csv(.part) written so far
  std::int32_t snapshots = 0;      ///< snapshots written so far (the next is snap_<snapshots>.xyz)
  std::vector<double> row_t;       ///< t [s] of every observables row so far
  std::vector<double> row_ek;      ///< E_k [J] of every row (Eq. 8), for the 2-s averages
  std::vector<double> row_em;      ///< E_m [J] of every row (Eq. 7)
  std::vector<std::int64_t> film;  ///< filming cursor (render::Filmer::checkpoint()); empty without views
  std::string analysis;  ///< the analysis samples so far (RunAnalysis::save_state()); empty without analysis or before
                         ///< version 5
};

/// A checkpoint that cannot be used; what() says why.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Appends values to a byte string: numbers as their bytes, vectors as a 64-bit count and their
/// elements, records (types with a template member fields(f), or a free visit_fields(r, f)) as
/// their fields in order.
struct ByteWriter {
  std::string out;  ///< the bytes so far
  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      out.append(reinterpret_cast<const char*>(&v), sizeof v);
    } else if constexpr (requires {
                           v.size();
                           v.data();
                           typename T::value_type;
                         }) {
      (*this)(static_cast<std::uint64_t>(v.size()));
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E>) {
        if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(E));
      } else {
        for (const E& e : v) (*this)(e);
      }
    } else if constexpr (requires { const_cast<T&>(v).fields(*this); }) {
      const_cast<T&>(v).fields(*this);  // fields() only reads here
    } else {
      visit_fields(const_cast<T&>(v), *this);  // a record whose field list is a free function
    }
  }
};

/// Reads what ByteWriter wrote, in the same order; throws CheckpointError (naming `name`) on
/// a short or inconsistent input.
struct ByteReader {
  const std::string& in;  ///< the bytes
  std::string name;       ///< the file, for messages
  std::size_t pos = 0;    ///< next byte to read
  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_arithmetic_v<T>) {
      if (pos + sizeof v > in.size()) throw CheckpointError(name + ": truncated checkpoint");
      std::memcpy(&v, in.data() + pos, sizeof v);
      pos += sizeof v;
    } else if constexpr (requires {
                           v.resize(0);
                           v.data();
                           typename T::value_type;
                         }) {
      std::uint64_t n = 0;
      (*this)(n);
      using E = typename T::value_type;
      // Every element takes at least one byte: a count beyond what is left is damage.
      if (n > in.size() - pos) throw CheckpointError(name + ": truncated checkpoint");
      v.resize(static_cast<std::size_t>(n));
      if constexpr (std::is_arithmetic_v<E>) {
        if (n > (in.size() - pos) / sizeof(E)) throw CheckpointError(name + ": truncated checkpoint");
        if (n > 0) std::memcpy(v.data(), in.data() + pos, n * sizeof(E));
        pos += n * sizeof(E);
      } else {
        for (E& e : v) (*this)(e);
      }
    } else if constexpr (requires { v.fields(*this); }) {
      v.fields(*this);
    } else {
      visit_fields(v, *this);
    }
  }
};

/// Serialises s and c (with magic, version and CRC-32).
std::string encode_checkpoint(const State& s, const RunCursor& c);
/// Parses a checkpoint; throws CheckpointError (naming `name`) on any mismatch.
void decode_checkpoint(const std::string& bytes, const std::string& name, State& s, RunCursor& c);
/// Reads and parses the checkpoint file at path; throws CheckpointError on a file that cannot
/// be read ("path: cannot open the checkpoint: <strerror> (<errno name>)") or any mismatch.
void read_checkpoint(const std::string& path, State& s, RunCursor& c);

}  // namespace magbeads::sim
