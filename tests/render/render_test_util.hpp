// Shared helpers of the render tests: tiny snapshots, a view with every overlay, pixel probes.
#pragma once

#include "render/image.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/params.hpp"

#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace magbeads::render::test {

/// An empty scratch folder private to this process (removed first); created unless `create` is false.
inline std::filesystem::path temp_dir(const std::string& name, bool create = true) {
  const auto d = std::filesystem::temp_directory_path() / ("magbeads_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  if (create) std::filesystem::create_directories(d);
  return d;
}

/// A 20 mm x 20 mm x 1.8 mm cell at z_cell = 0.1 mm with the given bead centres [m].
inline sim::Snapshot snapshot(const std::vector<std::array<double, 3>>& pos) {
  sim::Snapshot s;
  s.time = 1.234;
  s.b = 0.03;
  s.z_cell = 1e-4;
  s.lx = 20e-3;
  s.ly = 20e-3;
  s.h = 1.8e-3;
  s.diameter = 1e-3;
  s.pos = pos;
  return s;
}

/// n beads at reproducible pseudo-random places (own mapping of mt19937 output, identical on
/// every standard library), heights between the floor and the lid.
inline sim::Snapshot random_snapshot(int n, unsigned seed) {
  std::mt19937 gen(seed);
  auto u = [&] { return static_cast<double>(gen() >> 8) / 16777216.0; };
  std::vector<std::array<double, 3>> pos;
  for (int i = 0; i < n; ++i)
    pos.push_back({0.5e-3 + u() * 19e-3, 0.5e-3 + u() * 19e-3, 1e-4 + 0.585e-3 + u() * 0.63e-3});
  sim::Snapshot s = snapshot(pos);
  std::vector<double> domain, chain;
  for (int i = 0; i < n; ++i) {
    domain.push_back(static_cast<double>(i % 4) - 1.0);  // -1, 0, 1, 2
    chain.push_back(static_cast<double>(i / 3));
  }
  s.fields["domain"] = domain;
  s.fields["chain"] = chain;
  return s;
}

/// A width x height view with every overlay: the text "t = {t} s   B = {B} G", the colour bar
/// and the scale bar.
inline sim::ViewSpec overlay_view(sim::ViewSpec::Projection view, int width, int height) {
  sim::ViewSpec v;
  v.view = view;
  v.width = width;
  v.height = height;
  v.overlay = "t = {t} s   B = {B} G";
  v.colorbar = true;
  v.scalebar = true;
  return v;
}

/// RGB of pixel (x, y) as floats in [0, 1].
inline std::array<float, 3> rgb(const Image& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  return {p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f};
}

}  // namespace magbeads::render::test
