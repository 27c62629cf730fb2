// Built when MAGBEADS_RENDER is OFF: the rendering commands explain why they cannot run.
#include <ostream>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/exit_code.hpp"

namespace magbeads::app {

sim::RunHooks make_film_hooks(const sim::Params&, const std::string&) {
  throw std::runtime_error("this magbeads was built without the renderer (-DMAGBEADS_RENDER=OFF)");
}
int cmd_render(const std::string&, const std::string&, const std::string&, const std::vector<std::string>&,
               const std::string&, const std::string&, std::ostream& err) {
  err << "magbeads render: built without the renderer (-DMAGBEADS_RENDER=OFF)\n";
  return app::exit_bad_input;
}
int cmd_panel(const std::string&, std::ostream& err) {
  err << "magbeads panel: built without the renderer (-DMAGBEADS_RENDER=OFF)\n";
  return app::exit_bad_input;
}

}  // namespace magbeads::app
