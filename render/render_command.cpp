// The entry points that read snapshot files (sim::read_xyz): kept apart from panel.cpp so that
// tests of the panel layout link without the snapshot reader.
#include "render/chart.hpp"
#include "render/filmer.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/panel.hpp"
#include "render/renderer.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/outcome.hpp"
#include "sim/model/params.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <vector>

namespace magbeads::render {

int run_panel(const std::string& spec_yaml_path, std::ostream& err) {
  return run_panel(spec_yaml_path, err, [](const std::string& path) { return sim::read_xyz(path); });
}

int render_snapshot_command(const std::string& xyz, const std::string& out_png, const sim::ViewSpec& view,
                            sim::GlBackend backend, std::ostream& err) {
  try {
    const sim::Snapshot s = sim::read_xyz(xyz);
    const Frame f = build_frame(s, view);
    Renderer r(backend);
    write_png(out_png, r.render(f, view.width, view.height, view.antialias));
    return sim::exit_code(sim::RunOutcome::ok);
  } catch (const sim::XyzError& e) {  // a bad or missing snapshot is bad input
    err << "magbeads render: " << e.what() << "\n";
    return sim::exit_code(sim::RunOutcome::bad_input);
  } catch (const std::invalid_argument& e) {  // a view that cannot be drawn
    err << "magbeads render: " << e.what() << "\n";
    return sim::exit_code(sim::RunOutcome::bad_input);
  } catch (const std::exception& e) {  // GL or I/O failure
    err << "magbeads render: " << e.what() << "\n";
    return sim::exit_code(sim::RunOutcome::internal);
  }
}

int film_snapshots_command(const sim::Params& scene, const std::string& run_dir, const std::string& outdir,
                           const std::string& film, double interval, std::ostream& err) {
  namespace fs = std::filesystem;
  const std::string me = "magbeads render: ";
  sim::Params p = scene;
  // The films to make, with nothing written yet.
  p.output.views.clear();
  if (!film.empty()) {
    std::vector<sim::FilmSpec> one;
    std::string names;
    for (const sim::FilmSpec& f : p.output.films) {
      if (f.name == film) one.push_back(f);
      names += (names.empty() ? "" : ", ") + f.name;
    }
    if (one.empty()) {
      err << me << "the scene has no film named \"" << film << "\"" << (names.empty() ? "" : " (it has " + names + ")")
          << "\n";
      return 2;
    }
    p.output.films = one;
  }
  if (p.output.films.empty()) {
    err << me << "the scene has no output.films to make from " << run_dir << "'s snapshots\n";
    return 2;
  }
  for (sim::FilmSpec& f : p.output.films) {
    if (interval > 0) f.interval = interval;
    for (const char* ext : {".mp4", ""}) {
      const fs::path out = fs::path(outdir) / (f.name + ext);
      if ((*ext ? f.mp4 : f.png) && fs::exists(out)) {
        err << me << out.string() << " already exists; choose another -o\n";
        return 2;
      }
    }
  }
  p.output.checkpoint_interval = 0;  // one movie, no segments to join
  p.output.checkpoint_wall_interval = 0;
  // The snapshots in time order: the numbered ones, then final.xyz (or failed.xyz).
  std::vector<fs::path> snaps;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(run_dir) / "snapshots", ec))
    if (std::regex_match(e.path().filename().string(), std::regex(R"(snap_\d+\.xyz)"))) snaps.push_back(e.path());
  std::sort(snaps.begin(), snaps.end());
  for (const char* last : {"final.xyz", "failed.xyz"})
    if (fs::exists(fs::path(run_dir) / "snapshots" / last)) snaps.push_back(fs::path(run_dir) / "snapshots" / last);
  if (snaps.empty()) {
    err << me << run_dir << " has no snapshots (snapshots/snap_NNNNNN.xyz, final.xyz)\n";
    return 2;
  }
  try {
    Filmer filmer(p, outdir);
    for (const char* csv : {"observables.csv", "structure.csv"}) {
      const fs::path path = fs::path(run_dir) / csv;
      if (!fs::exists(path)) continue;
      std::ifstream in(path);
      std::string header, line;
      if (std::getline(in, header))
        while (std::getline(in, line)) filmer.add_row(header, line);
    }
    for (const fs::path& path : snaps) {
      sim::Snapshot s;
      try {
        s = sim::read_xyz(path.string());
      } catch (const sim::XyzError& e) {
        // Nothing half made stays behind.
        filmer.finish();
        for (const sim::FilmSpec& f : p.output.films) {
          fs::remove(fs::path(outdir) / (f.name + ".mp4"), ec);
          if (f.png) fs::remove_all(fs::path(outdir) / f.name, ec);
        }
        err << me << e.what() << "\n";
        return 2;
      }
      if (s.time + 1e-9 >= filmer.next_time()) filmer.capture(s);
    }
    filmer.finish();
    return 0;
  } catch (const std::invalid_argument& e) {
    err << me << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << me << e.what() << "\n";
    return 1;
  }
}

}  // namespace magbeads::render
