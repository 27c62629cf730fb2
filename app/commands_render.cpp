// The rendering commands and filming hooks, built when MAGBEADS_RENDER is ON.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "app/commands.hpp"
#include "app/exit_code.hpp"
#include "render/filmer.hpp"
#include "render/panel.hpp"
#include "sim/io/scene.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/io/units.hpp"

namespace magbeads::app {

namespace {

// How a run films: in the background while the simulation leaves a core idle (FilmerOptions).
render::FilmerOptions film_options(const sim::Params& p) {
  render::FilmerOptions o;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.background = sim::resolved_threads(p.run.threads, p.init.n) < cores;
  return o;
}

// `magbeads render RUN_DIR`: the run's snapshots filmed into its scene's films (or --scene S's).
int cmd_film_run(const std::string& run_dir, const std::string& outdir, const std::string& scene,
                 const std::vector<std::string>& sets, const std::string& film, const std::string& interval_text,
                 std::ostream& err) {
  if (!sets.empty()) {
    err << "magbeads render: a run folder is filmed through its films; the view options (--view, --color, "
           "--width, --height, --crop, --slab, --gl) are for a snapshot (a run folder takes --film, --interval, "
           "--scene, -o)\n";
    return app::exit_bad_input;
  }
  double interval = 0;
  if (!interval_text.empty()) {
    try {
      interval = sim::parse_quantity(interval_text, sim::Dim::time);
    } catch (const std::exception& e) {
      err << "magbeads render: --interval: " << e.what() << "\n";
      return app::exit_bad_input;
    }
    if (!(interval > 0)) {
      err << "magbeads render: --interval must be positive\n";
      return app::exit_bad_input;
    }
  }
  sim::Params p;
  try {
    // The run's own scene (its duration and field give the charts' axes); --scene S brings its films.
    p = sim::load_scene((std::filesystem::path(run_dir) / "scene.resolved.yaml").string(), {},
                        sim::LoadOptions{.allow_unstable = true});
    if (!scene.empty())
      p.output.films = sim::load_scene(scene, {}, sim::LoadOptions{.allow_unstable = true}).output.films;
  } catch (const sim::SceneError& e) {
    err << e.what() << "\n";
    return app::exit_bad_input;
  }
  return render::film_snapshots_command(p, run_dir, outdir.empty() ? run_dir + "/snapshot_films" : outdir, film,
                                        interval, err);
}

}  // namespace

sim::RunHooks make_film_hooks(const sim::Params& p, const std::string& outdir) {
  auto filmer = std::make_shared<render::Filmer>(p, outdir, film_options(p));  // throws when no GL backend works
  sim::RunHooks h;
  h.next_frame_time = [filmer] { return filmer->next_time(); };
  h.frame = [filmer](const sim::Snapshot& s) { filmer->capture(s); };
  h.finish = [filmer](bool keep_segments) { filmer->finish(keep_segments); };
  h.checkpoint = [filmer] { return filmer->checkpoint(); };
  h.resume = [filmer](const std::vector<std::int64_t>& cursor) { filmer->resume(cursor); };
  h.row = [filmer](const std::string& header, const std::string& row) { filmer->add_row(header, row); };
  return h;
}

int cmd_render(const std::string& xyz, const std::string& out_png, const std::string& scene,
               const std::vector<std::string>& sets, const std::string& film, const std::string& interval,
               std::ostream& err) {
  if (xyz.empty()) {
    err << "magbeads render: no snapshot given (magbeads render SNAPSHOT.xyz -o out.png)\n";
    return app::exit_bad_input;
  }
  if (std::filesystem::is_directory(xyz)) return cmd_film_run(xyz, out_png, scene, sets, film, interval, err);
  if (!film.empty() || !interval.empty()) {
    err << "magbeads render: --film and --interval are for a run folder (magbeads render RUN_DIR), not a snapshot\n";
    return app::exit_bad_input;
  }
  // The view: the scene's first view when --scene is given, else a default top view; the
  // command-line options then override single fields through the scene loader, so they are
  // checked (names, sizes, units) exactly as scene keys are.
  sim::Params p;
  try {
    if (scene.empty()) {
      p = sim::load_scene_text("output: {views: [{name: render, mp4: false, png: true}]}\n", "--view", sets);
    } else {
      p = sim::load_scene(scene, sets);
      if (p.output.views.empty())
        p = sim::load_scene(scene, [&] {
          auto s2 = sets;
          s2.insert(s2.begin(), "output.views=[{name: render, mp4: false, png: true}]");
          return s2;
        }());
    }
  } catch (const sim::SceneError& e) {
    err << e.what() << "\n";
    return app::exit_bad_input;
  }
  const std::string out = out_png.empty() ? xyz.substr(0, xyz.rfind('.')) + ".png" : out_png;
  return render::render_snapshot_command(xyz, out, p.output.views.front(), p.output.gl, err);
}

int cmd_panel(const std::string& spec, std::ostream& err) {
  if (spec.empty()) {
    err << "magbeads panel: no panel spec given\n";
    return app::exit_bad_input;
  }
  return render::run_panel(spec, err);
}

}  // namespace magbeads::app
