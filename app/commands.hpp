// The commands that need the renderer; without it they say so and fail.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "sim/model/params.hpp"
#include "sim/run/run.hpp"

namespace magbeads::app {

/// Hooks that film p's views into outdir (throws when no GL backend works).
sim::RunHooks make_film_hooks(const sim::Params& p, const std::string& outdir);
/// `magbeads render SNAPSHOT.xyz ...`: sets are the view's keys the options give
/// ("output.views[0].width=320", "output.gl=egl"), applied to --scene's first view or a default one.
/// `magbeads render RUN_DIR ...`: the run's snapshots filmed through its films (or --scene's);
/// film picks one of them, interval (a time with its unit) spaces the frames; both only for a
/// run folder, empty for none.
int cmd_render(const std::string& xyz, const std::string& out_png, const std::string& scene,
               const std::vector<std::string>& sets, const std::string& film, const std::string& interval,
               std::ostream& err);
/// `magbeads panel SPEC.yaml`
int cmd_panel(const std::string& spec, std::ostream& err);

}  // namespace magbeads::app
