// The rendering commands and filming hooks, built when MAGBEADS_RENDER is ON.
#include <cstdlib>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/exit_code.hpp"
#include "render/filmer.hpp"
#include "render/panel.hpp"
#include "sim/io/scene.hpp"
#include "sim/io/snapshot.hpp"

namespace magbeads::app {

sim::RunHooks make_film_hooks(const sim::Params& p, const std::string& outdir) {
  auto filmer = std::make_shared<render::Filmer>(p, outdir);  // throws when no GL backend works
  sim::RunHooks h;
  h.next_frame_time = [filmer] { return filmer->next_time(); };
  h.frame = [filmer](const sim::Snapshot& s) { filmer->capture(s); };
  h.finish = [filmer](bool keep_segments) { filmer->finish(keep_segments); };
  h.checkpoint = [filmer] { return filmer->checkpoint(); };
  h.resume = [filmer](const std::vector<std::int64_t>& cursor) { filmer->resume(cursor); };
  return h;
}

int cmd_render(const std::string& xyz, const std::string& out_png, const std::string& scene,
               const std::vector<std::string>& sets, std::ostream& err) {
  if (xyz.empty()) {
    err << "magbeads render: no snapshot given (magbeads render SNAPSHOT.xyz -o out.png)\n";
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
