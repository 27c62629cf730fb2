#include "sim/model/state.hpp"

#include <cmath>
#include <cstring>

namespace magbeads::sim {

namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& w : s) w = splitmix64(seed);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double Rng::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

void State::resize(std::size_t n) {
  for (auto* v :
       {&x,  &y,   &z,   &vx,  &vy,  &vz,  &wx,  &wy,       &wz,       &fx,    &fy,    &fz,        &tx,       &ty,
        &tz, &ffx, &ffy, &ffz, &nfx, &nfy, &nfz, &floor_nx, &floor_ny, &ref_x, &ref_y, &far_ref_x, &far_ref_y})
    v->assign(n, 0.0);
  floor_nz.assign(n, 1.0);
  floor_contact.assign(n, 0);
}

namespace {
// Copies in's members into out, its per-bead arrays through put(dst, src) (dst sized first).
template <class Put>
void renumber(const State& in, State& out, Put&& put) {
  const std::size_t n = in.size();
  auto each = [&](const auto& src, auto& dst) {
    if (src.size() != n) {  // an optional array left empty
      dst = src;
      return;
    }
    dst.resize(n);
    put(dst.data(), src.data());
  };
  each(in.x, out.x);
  each(in.y, out.y);
  each(in.z, out.z);
  each(in.vx, out.vx);
  each(in.vy, out.vy);
  each(in.vz, out.vz);
  each(in.wx, out.wx);
  each(in.wy, out.wy);
  each(in.wz, out.wz);
  each(in.fx, out.fx);
  each(in.fy, out.fy);
  each(in.fz, out.fz);
  each(in.tx, out.tx);
  each(in.ty, out.ty);
  each(in.tz, out.tz);
  each(in.ffx, out.ffx);
  each(in.ffy, out.ffy);
  each(in.ffz, out.ffz);
  each(in.nfx, out.nfx);
  each(in.nfy, out.nfy);
  each(in.nfz, out.nfz);
  each(in.floor_contact, out.floor_contact);
  each(in.floor_nx, out.floor_nx);
  each(in.floor_ny, out.floor_ny);
  each(in.floor_nz, out.floor_nz);
  each(in.ref_x, out.ref_x);
  each(in.ref_y, out.ref_y);
  each(in.far_ref_x, out.far_ref_x);
  each(in.far_ref_y, out.far_ref_y);
  out.has_reference = in.has_reference;
  out.t = in.t;
  out.step = in.step;
  out.rng = in.rng;
}
}  // namespace

void permute_state(const State& in, const std::vector<std::int32_t>& order, State& out) {
  const std::size_t n = order.size();
  renumber(in, out, [&](auto* dst, const auto* src) {
    for (std::size_t k = 0; k < n; ++k) dst[k] = src[order[k]];
  });
}

void permute_state_in_place(State& s, const std::vector<std::int32_t>& order, std::vector<double>& buf) {
  const std::size_t n = order.size();
  buf.resize(n);
  for (auto* v :
       {&s.x,   &s.y,        &s.z,        &s.vx,       &s.vy,    &s.vz,    &s.wx,        &s.wy,       &s.wz,  &s.fx,
        &s.fy,  &s.fz,       &s.tx,       &s.ty,       &s.tz,    &s.ffx,   &s.ffy,       &s.ffz,      &s.nfx, &s.nfy,
        &s.nfz, &s.floor_nx, &s.floor_ny, &s.floor_nz, &s.ref_x, &s.ref_y, &s.far_ref_x, &s.far_ref_y}) {
    if (v->size() != n) continue;  // an optional array left empty
    for (std::size_t k = 0; k < n; ++k) buf[k] = (*v)[order[k]];
    v->swap(buf);  // (buf now holds the old array: the next one's scratch)
  }
  if (s.floor_contact.size() == n) {
    std::vector<std::uint8_t> f(n);
    for (std::size_t k = 0; k < n; ++k) f[k] = s.floor_contact[order[k]];
    s.floor_contact.swap(f);
  }
}

void unpermute_state(const State& in, const std::vector<std::int32_t>& order, State& out) {
  const std::size_t n = order.size();
  renumber(in, out, [&](auto* dst, const auto* src) {
    for (std::size_t k = 0; k < n; ++k) dst[order[k]] = src[k];
  });
}

std::uint64_t state_hash(const State& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= c[i];
      h *= 1099511628211ULL;
    }
  };
  for (const auto* v :
       {&s.x,         &s.y,         &s.z,   &s.vx,  &s.vy,  &s.vz,       &s.wx,       &s.wy,       &s.wz,    &s.fx,
        &s.fy,        &s.fz,        &s.tx,  &s.ty,  &s.tz,  &s.floor_nx, &s.floor_ny, &s.floor_nz, &s.ref_x, &s.ref_y,
        &s.far_ref_x, &s.far_ref_y, &s.ffx, &s.ffy, &s.ffz, &s.nfx,      &s.nfy,      &s.nfz})
    mix(v->data(), v->size() * sizeof(double));
  mix(s.floor_contact.data(), s.floor_contact.size());
  mix(&s.t, sizeof s.t);
  mix(&s.step, sizeof s.step);
  mix(s.rng.s.data(), sizeof s.rng.s);
  return h;
}

}  // namespace magbeads::sim
