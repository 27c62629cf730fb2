// libFuzzer target: the scene loader (sim/io/scene.hpp) on arbitrary bytes.
//
// The input is a scene text, optionally followed by a NUL byte and --set overrides, one a
// line.  Every outcome but two is a finding: the loader either returns Params or throws
// SceneError (any other exception, a crash or a sanitizer report is a bug).  A scene that
// loads must pass validate() and read back from resolved_yaml() as the same Params; its
// stability margins must be computable without a trap.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "sim/io/scene.hpp"
#include "sim/physics/stability.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "scene_fuzz: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace magbeads::sim;
  const std::string all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  const std::string text = all.substr(0, nul);
  std::vector<std::string> sets;
  if (nul != std::string::npos) {
    std::size_t b = nul + 1;
    while (b <= all.size()) {
      std::size_t e = all.find('\n', b);
      if (e == std::string::npos) e = all.size();
      sets.push_back(all.substr(b, e - b));
      b = e + 1;
    }
  }
  Params p;
  try {
    p = load_scene_text(text, "fuzz.yaml", sets, {.allow_unstable = (size % 2) == 1});
  } catch (const SceneError& e) {
    if (e.diagnostics.empty()) finding("SceneError without a diagnostic");
    return 0;
  } catch (const std::exception& e) {
    finding(std::string("load_scene_text threw something other than SceneError: ") + e.what());
  }
  // A loaded scene round-trips exactly and has margins.
  const std::string resolved = resolved_yaml(p);
  try {
    const Params q = load_scene_text(resolved, "resolved.yaml", {}, {.allow_unstable = true});
    if (!same_params(p, q)) finding("resolved_yaml does not read back as the same Params:\n" + resolved);
  } catch (const std::exception& e) {
    finding(std::string("resolved_yaml of a loaded scene does not load: ") + e.what() + "\n" + resolved);
  }
  const Margins m = stability_margins(p);
  (void)m;
  return 0;
}
