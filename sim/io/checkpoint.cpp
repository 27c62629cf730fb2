#include "sim/io/checkpoint.hpp"

#include <zlib.h>

#include <cstring>

#include "sim/io/file_io.hpp"

namespace magbeads::sim {

namespace {

constexpr char kMagic[8] = {'M', 'B', 'C', 'K', 'P', 'T', '\0', '\0'};
// 2: far-field forces ffx, ffy, ffz (multiple time stepping), filming cursor;
// 3: near-field forces nfx, nfy, nfz (magnetic.near_every);
// 4: the far cluster list's reference positions far_ref_x, far_ref_y (neighbour.far_skin;
// empty, or one per bead); 5: the analysis samples so far (RunCursor::analysis).  Versions 2
// to 4 are still read: a state without near forces gets them evaluated where a World made from
// it starts, one without far references builds the far list from ref_x, ref_y, and one without
// analysis samples resumes only a run without analysis (run.cpp refuses the others).
constexpr std::uint32_t kVersion = 5;
constexpr std::uint32_t kOldestVersion = 2;

struct Writer {
  std::string out;
  template <class T>
  void put(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_vec(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  const std::string& in;
  const std::string& name;
  std::size_t pos = 0;
  void need(std::size_t n) const {
    if (pos + n > in.size()) throw CheckpointError(name + ": truncated checkpoint");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  template <class T>
  void get_vec(std::vector<T>& v, std::uint64_t expect) {
    const auto n = get<std::uint64_t>();
    if (expect != UINT64_MAX && n != expect) throw CheckpointError(name + ": inconsistent array size in checkpoint");
    if (n > (in.size() - pos) / sizeof(T)) throw CheckpointError(name + ": truncated checkpoint");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), in.data() + pos, n * sizeof(T));  // an empty vector's data() may be null
    pos += n * sizeof(T);
  }
};

template <class F>
void for_each_array(State& s, std::uint32_t version, F f) {
  for (auto* v :
       {&s.x,  &s.y,  &s.z,  &s.vx,       &s.vy,       &s.vz,       &s.wx,    &s.wy,    &s.wz,  &s.fx,  &s.fy, &s.fz,
        &s.tx, &s.ty, &s.tz, &s.floor_nx, &s.floor_ny, &s.floor_nz, &s.ref_x, &s.ref_y, &s.ffx, &s.ffy, &s.ffz})
    f(*v);
  if (version >= 3)
    for (auto* v : {&s.nfx, &s.nfy, &s.nfz}) f(*v);
}

}  // namespace

std::string encode_checkpoint(const State& s, const RunCursor& c) {
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.put(kVersion);
  w.put(static_cast<std::uint64_t>(s.size()));
  for_each_array(const_cast<State&>(s), kVersion, [&](const std::vector<double>& v) { w.put_vec(v); });
  w.put_vec(s.far_ref_x);
  w.put_vec(s.far_ref_y);
  w.put_vec(s.floor_contact);
  w.put(static_cast<std::uint8_t>(s.has_reference));
  w.put(s.t);
  w.put(s.step);
  for (const auto word : s.rng.s) w.put(word);
  w.put(c.csv_bytes);
  w.put(c.snapshots);
  w.put_vec(c.row_t);
  w.put_vec(c.row_ek);
  w.put_vec(c.row_em);
  w.put_vec(c.film);
  w.put_vec(std::vector<char>(c.analysis.begin(), c.analysis.end()));
  const auto crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(w.out.data()), static_cast<uInt>(w.out.size())));
  w.put(crc);
  return w.out;
}

void decode_checkpoint(const std::string& bytes, const std::string& name, State& s, RunCursor& c) {
  if (bytes.size() < sizeof kMagic + 4 + 8 + 4 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(name + ": not a magbeads checkpoint");
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  const auto crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size() - 4)));
  if (crc != stored) throw CheckpointError(name + ": checksum mismatch (corrupt or truncated checkpoint)");
  const std::string body = bytes.substr(0, bytes.size() - 4);
  Reader r{body, name, sizeof kMagic};
  const auto version = r.get<std::uint32_t>();
  if (version < kOldestVersion || version > kVersion)
    throw CheckpointError(name + ": checkpoint format version " + std::to_string(version) + ", this magbeads reads " +
                          std::to_string(kOldestVersion) + " to " + std::to_string(kVersion));
  const auto n = r.get<std::uint64_t>();
  State t;
  for_each_array(t, version, [&](std::vector<double>& v) { r.get_vec(v, n); });
  if (version >= 4) {
    r.get_vec(t.far_ref_x, UINT64_MAX);
    r.get_vec(t.far_ref_y, t.far_ref_x.size());
    if (!t.far_ref_x.empty() && t.far_ref_x.size() != n)
      throw CheckpointError(name + ": inconsistent array size in checkpoint");
  }
  r.get_vec(t.floor_contact, n);
  t.has_reference = r.get<std::uint8_t>() != 0;
  t.t = r.get<double>();
  t.step = r.get<std::int64_t>();
  for (auto& word : t.rng.s) word = r.get<std::uint64_t>();
  RunCursor k;
  k.csv_bytes = r.get<std::int64_t>();
  k.snapshots = r.get<std::int32_t>();
  r.get_vec(k.row_t, UINT64_MAX);
  r.get_vec(k.row_ek, k.row_t.size());
  r.get_vec(k.row_em, k.row_t.size());
  r.get_vec(k.film, UINT64_MAX);
  if (version >= 5) {
    std::vector<char> analysis;
    r.get_vec(analysis, UINT64_MAX);
    k.analysis.assign(analysis.begin(), analysis.end());
  }
  if (r.pos != body.size()) throw CheckpointError(name + ": trailing bytes in checkpoint");
  s = std::move(t);
  c = std::move(k);
}

void read_checkpoint(const std::string& path, State& s, RunCursor& c) {
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const IoError& e) {
    throw CheckpointError(path + ": cannot " + e.op + " the checkpoint: " + e.reason());
  }
  decode_checkpoint(bytes, path, s, c);
}

}  // namespace magbeads::sim
