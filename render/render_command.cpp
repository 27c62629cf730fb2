// The entry points that read snapshot files (sim::read_xyz): kept apart from panel.cpp so that
// tests of the panel layout link without the snapshot reader.
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/panel.hpp"
#include "render/renderer.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/outcome.hpp"
#include "sim/model/params.hpp"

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

}  // namespace magbeads::render
