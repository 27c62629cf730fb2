// `magbeads vtk RUN_DIR`: the run's snapshots as the series output.vtk writes (vtk_output.hpp).
#include "app/commands_vtk.hpp"

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <vector>

#include "app/exit_code.hpp"
#include "sim/io/scene.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/run/run.hpp"
#include "sim/run/vtk_output.hpp"

namespace magbeads::app {

namespace fs = std::filesystem;

namespace {

// The run's snapshots in time order: snap_NNNNNN.xyz by number, then final.xyz or failed.xyz.
std::vector<fs::path> run_snapshots(const fs::path& dir) {
  std::vector<fs::path> numbered, last;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".xyz") continue;
    if (name.rfind("snap_", 0) == 0)
      numbered.push_back(e.path());
    else if (name == "final.xyz" || name == "failed.xyz")
      last.push_back(e.path());
  }
  std::sort(numbered.begin(), numbered.end());
  std::sort(last.begin(), last.end());
  numbered.insert(numbered.end(), last.begin(), last.end());
  return numbered;
}

// The scene of the run; false, with the message on err, when it cannot be loaded.
bool load_run_scene(const VtkCommand& c, sim::Params& p, std::ostream& err) {
  const std::string path = c.scene.empty() ? (fs::path(c.run_dir) / "scene.resolved.yaml").string() : c.scene;
  if (c.scene.empty() && !fs::exists(path)) {
    err << "magbeads vtk: " << c.run_dir << " holds no scene.resolved.yaml (is it a run's folder?); name its scene "
        << "with --scene\n";
    return false;
  }
  try {
    p = sim::load_scene(path, {}, {.allow_unstable = true});
  } catch (const sim::SceneError& e) {
    err << e.what() << "\nmagbeads vtk: " << path << " is not a valid scene\n";
    return false;
  }
  return true;
}

// Every snapshot, read before anything is written; false, with the message on err, at the first
// that cannot be read.
bool read_snapshots(const std::vector<fs::path>& paths, std::vector<sim::Snapshot>& snaps, std::ostream& err) {
  try {
    for (const auto& f : paths) snaps.push_back(sim::read_xyz(f.string()));
  } catch (const sim::XyzError& e) {
    err << "magbeads vtk: " << e.what() << "\n";
    return false;
  }
  return true;
}

}  // namespace

int cmd_vtk(const VtkCommand& c, std::ostream& out, std::ostream& err) {
  if (c.run_dir.empty()) {
    err << "magbeads vtk: no run folder given\n";
    return exit_bad_input;
  }
  const fs::path snapdir = fs::path(c.run_dir) / "snapshots";
  const std::vector<fs::path> paths = run_snapshots(snapdir);
  if (paths.empty()) {
    err << "magbeads vtk: " << snapdir.string() << " holds no snapshots (snap_NNNNNN.xyz, final.xyz)\n";
    return exit_bad_input;
  }
  sim::Params p;
  if (!load_run_scene(c, p, err)) return exit_bad_input;
  const std::string outdir = c.outdir.empty() ? (fs::path(c.run_dir) / "vtk").string() : c.outdir;
  if (const std::string e = sim::check_outdir(outdir, c.force); !e.empty()) {
    err << "magbeads vtk: " << e << "\n";
    return exit_bad_input;
  }
  std::vector<sim::Snapshot> snaps;
  if (!read_snapshots(paths, snaps, err)) return exit_bad_input;

  fs::create_directories(outdir);
  sim::VtkSeries series(outdir, p, p.analysis.contact_tol);
  series.write_cell();
  for (std::size_t k = 0; k < snaps.size(); ++k) series.add(sim::vtk_tag(paths[k].filename().string()), snaps[k]);
  out << "magbeads vtk: " << snaps.size() << " snapshot(s), " << series.tags().size()
      << " time step(s) from t = " << series.times().front() << " s to " << series.times().back() << " s in " << outdir
      << ": open beads.pvd and contacts.pvd (and cell.vtp) in ParaView\n";
  return exit_ok;
}

}  // namespace magbeads::app
