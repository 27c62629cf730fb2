// `magbeads vtk`: an existing run's snapshots as a VTK time series for ParaView.
#pragma once

#include <iosfwd>
#include <string>

namespace magbeads::app {

/// What `magbeads vtk RUN_DIR [-o OUT] [--scene S] [--force]` was given.
struct VtkCommand {
  std::string run_dir;  ///< the run's folder (its snapshots/ and scene.resolved.yaml)
  std::string outdir;   ///< where the series goes; empty: RUN_DIR/vtk
  std::string scene;    ///< the scene whose contact law and analysis apply; empty: RUN_DIR/scene.resolved.yaml
  bool force = false;   ///< write into an outdir that already holds files
};

/// Writes the series (sim/run/vtk_output.hpp) of every snapshot of the run, contacts recomputed
/// from positions and velocities with the scene's contact rule and law; reports on out and
/// err; returns the exit code (2 for bad input, with nothing written).
int cmd_vtk(const VtkCommand& c, std::ostream& out, std::ostream& err);

}  // namespace magbeads::app
