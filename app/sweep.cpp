// `magbeads sweep`, and the only code that knows MPI.
//
// Every rank loads and validates the whole sweep itself (deterministic, so no broadcast is
// needed), rank 0 checks and creates the output folder while the others wait, each rank runs
// the variants v with v mod size == rank (static round robin), one after another with all
// the threads the scene asks for, and the rows come back to rank 0 as JSON text, which
// writes sweep.csv and sweep.json.  Without mpirun there is one rank and no MPI at all:
// MPI_Init is never called, so `magbeads run` and a serial sweep never touch MPI.
#include "app/sweep.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/exit_code.hpp"
#include "app/progress.hpp"
#include "sim/run/run.hpp"
#include "sim/run/sweep.hpp"

#ifdef MAGBEADS_HAVE_MPI
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace magbeads::app {

namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_interrupted{false};
void on_signal(int) {
  g_interrupted = true;
  sim::request_stop();
}

// Whether mpirun (Open MPI, or a PMI launcher) started this process, and how many ranks.
int launcher_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
  if (std::getenv("PMIX_RANK") || std::getenv("PMI_RANK")) return 2;  // size unknown, but launched
  return 0;
}

// The processes: rank, size, and collective helpers that are no-ops for one process.
class Ranks {
 public:
  Ranks() {
#ifdef MAGBEADS_HAVE_MPI
    if (launcher_size() > 0) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      mpi_ = true;
    }
#endif
  }
  ~Ranks() {
#ifdef MAGBEADS_HAVE_MPI
    if (mpi_) MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool mpi() const { return mpi_; }

  // Rank 0's value, on every rank.
  int broadcast(int v) const {
#ifdef MAGBEADS_HAVE_MPI
    if (mpi_) MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    return v;
  }
  void barrier() const {
#ifdef MAGBEADS_HAVE_MPI
    if (mpi_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  // Every rank's text, on rank 0 (in rank order); others get an empty list.
  std::vector<std::string> gather(const std::string& text) const {
#ifdef MAGBEADS_HAVE_MPI
    if (mpi_) {
      int len = static_cast<int>(text.size());
      std::vector<int> lens(rank_ == 0 ? size_ : 0), offs(rank_ == 0 ? size_ : 0);
      MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
      std::string all;
      if (rank_ == 0) {
        int total = 0;
        for (int r = 0; r < size_; ++r) {
          offs[r] = total;
          total += lens[r];
        }
        all.resize(static_cast<std::size_t>(total));
      }
      MPI_Gatherv(text.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
      std::vector<std::string> out;
      for (int r = 0; r < static_cast<int>(lens.size()); ++r) out.push_back(all.substr(offs[r], lens[r]));
      return out;
    }
#endif
    return {text};
  }

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

}  // namespace

int cmd_sweep(const SweepArgs& a, std::ostream& err) {
#ifndef MAGBEADS_HAVE_MPI
  if (launcher_size() > 1) {
    err << "magbeads sweep: started by mpirun, but this magbeads was built without MPI (-DMAGBEADS_MPI=OFF); "
           "every process would run every variant. Run it without mpirun, or build with libopenmpi-dev\n";
    return app::exit_bad_input;
  }
#endif
  Ranks ranks;
  const bool lead = ranks.rank() == 0;
  auto say = [&](const std::string& line) {
    if (ranks.size() > 1) err << "[rank " << ranks.rank() << "] ";
    err << line << std::flush;
  };
  if (a.scene.empty() || a.outdir.empty()) {
    if (lead) err << "magbeads sweep: usage: magbeads sweep SCENE.yaml -o DIR [--set key=value]... [--threads N] [--force] [--resume]\n";
    return app::exit_bad_input;
  }

  // Every variant is validated before anything is written.
  sim::Sweep sw;
  try {
    sw = a.load ? a.load(a.scene, a.sets) : sim::load_sweep(a.scene, a.sets);
  } catch (const sim::SceneError& e) {
    if (lead)
      err << e.what() << "\nmagbeads: " << e.diagnostics.size() << " problem(s) in the sweep; nothing was written\n";
    return app::exit_bad_input;
  }
  sim::SweepOptions opt;
  opt.outdir = a.outdir;
  opt.scene_path = a.scene;
  opt.force = a.force;
  opt.resume = a.resume;
  opt.make_hooks = [](const sim::Params& p, const std::string& out) { return make_film_hooks(p, out); };
  opt.make_progress = [](std::ostream& run_log) { return progress_bar(run_log); };

  // Rank 0 checks and makes the folder; the others wait for its verdict.
  int ok = 1;
  if (lead) {
    if (const std::string e = sim::check_sweep_outdir(sw, opt); !e.empty()) {
      err << "magbeads sweep: " << e << "\n";
      ok = 0;
    } else {
      std::error_code ec;
      fs::create_directories(fs::path(a.outdir) / "logs", ec);
      if (ec) {
        err << "magbeads sweep: cannot create " << a.outdir << ": " << ec.message() << "\n";
        ok = 0;
      }
    }
  }
  if (!ranks.broadcast(ok)) return app::exit_bad_input;
  ranks.barrier();

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const std::size_t n = sw.variants.size();
  if (lead) {
    std::ostringstream m;
    m << "magbeads sweep: " << n << " variant(s) of " << a.scene << " into " << a.outdir;
    if (ranks.size() > 1) m << " on " << ranks.size() << " MPI ranks";
    m << "; each run's log is in " << (fs::path(a.outdir) / "logs").string() << "/\n";
    err << m.str() << std::flush;
  }
  std::vector<sim::SweepRow> rows = sim::pending_rows(sw);
  std::string mine;  // this rank's rows, one JSON line each
  for (std::size_t v = static_cast<std::size_t>(ranks.rank()); v < n; v += static_cast<std::size_t>(ranks.size())) {
    if (g_interrupted) break;
    const std::string name = sw.variants[v].name;
    say("magbeads sweep: [" + std::to_string(v + 1) + "/" + std::to_string(n) + "] " + name + " ...\n");
    std::ofstream log(fs::path(a.outdir) / "logs" / (name + ".log"), a.resume ? std::ios::app : std::ios::trunc);
    const sim::SweepRow r = sim::run_variant(sw, v, opt, log);
    std::ostringstream m;
    m << "magbeads sweep: [" << v + 1 << "/" << n << "] " << name << ": " << r.status;
    if (r.status != "ok") m << " (exit " << (r.outcome ? exit_code(*r.outcome) : -1) << (r.error.empty() ? "" : ": " + r.error) << ")";
    m << std::fixed << std::setprecision(1) << ", " << r.wall_s << " s\n";
    say(m.str());
    rows[v] = r;
    mine += sim::row_to_json(r) + "\n";
    // One process keeps the table current after each variant (not yet run: pending).
    if (ranks.size() == 1) sim::write_sweep_table(sw, rows, opt, 1);
  }

  // Rank 0 gathers every rank's rows and writes the table.
  const std::vector<std::string> parts = ranks.gather(mine);
  int code = app::exit_ok;
  if (lead) {
    for (const auto& part : parts) {
      std::istringstream in(part);
      std::string line;
      while (std::getline(in, line))
        if (!line.empty()) {
          sim::SweepRow r = sim::row_from_json(line);
          rows.at(static_cast<std::size_t>(r.index)) = std::move(r);
        }
    }
    sim::write_sweep_table(sw, rows, opt, ranks.size());
    code = exit_code(sim::sweep_outcome(rows));
    int good = 0, failed = 0, left = 0;
    for (const auto& r : rows) (r.status == "ok" ? good : (r.status == "failed" ? failed : left))++;
    err << "magbeads sweep: " << good << " ok, " << failed << " failed, " << left << " not finished; table in "
        << (fs::path(a.outdir) / "sweep.csv").string() << " and sweep.json"
        << (left ? "; continue with --resume" : "") << "\n";
  }
  return ranks.broadcast(code);
}

}  // namespace magbeads::app
