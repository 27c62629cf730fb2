// Built against magbeads_physics alone (tests/CMakeLists.txt, tests Layering.*): a physics
// source reaches its own layer's headers and the model's; with MAGBEADS_PROBE_UP it includes
// a header of the run layer above it, which must fail to build ("No such file or directory").
#include "sim/model/params.hpp"
#include "sim/physics/world.hpp"
#ifdef MAGBEADS_PROBE_UP
#include "sim/run/run.hpp"
#endif

int magbeads_layering_probe() { return sizeof(magbeads::sim::Params) > 0; }
