// Checkpoints: everything a run needs to continue exactly, in one checksummed file.
//
// Layout (little-endian, as the machine writes it): the magic "MBCKPT\0\0", a
// format version, the bead count, the State's arrays and scalars in a fixed
// order, the run's output cursors, and a CRC-32 (zlib) of all that precedes it.
// A file with a wrong magic, version, size or checksum is refused whole.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/state.hpp"

namespace magbeads::sim {

/// Where a run's outputs stood when the checkpoint was taken.
struct RunCursor {
  std::int64_t csv_bytes = 0;   ///< bytes of observables.csv(.part) written so far
  std::int32_t snapshots = 0;   ///< snapshots written so far (the next is snap_<snapshots>.xyz)
  std::vector<double> row_t;    ///< t [s] of every observables row so far
  std::vector<double> row_ek;   ///< E_k [J] of every row (Eq. 8), for the 2-s averages
  std::vector<double> row_em;   ///< E_m [J] of every row (Eq. 7)
  std::vector<std::int64_t> film;  ///< filming cursor (render::Filmer::checkpoint()); empty without views
};

/// A checkpoint that cannot be used; what() says why.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Serialises s and c (with magic, version and CRC-32).
std::string encode_checkpoint(const State& s, const RunCursor& c);
/// Parses a checkpoint; throws CheckpointError (naming `name`) on any mismatch.
void decode_checkpoint(const std::string& bytes, const std::string& name, State& s, RunCursor& c);

}  // namespace magbeads::sim
