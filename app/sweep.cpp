// `magbeads sweep`, and the only code that knows MPI.
//
// Every rank loads and validates the whole sweep itself (deterministic, so no broadcast is
// needed), rank 0 locks, checks and creates the output folder while the others wait (a
// folder that another sweep holds stops every rank before anything is written), each rank runs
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

// Without MPI, a launch by mpirun would run every variant in every process: refused, with
// the message printed.
bool refuse_launch_without_mpi([[maybe_unused]] std::ostream& err) {
#ifndef MAGBEADS_HAVE_MPI
  if (launcher_size() > 1) {
    err << "magbeads sweep: started by mpirun, but this magbeads was built without MPI (-DMAGBEADS_MPI=OFF); "
           "every process would run every variant. Run it without mpirun, or build with libopenmpi-dev\n";
    return true;
  }
#endif
  return false;
}

// What every variant's run is given.
sim::SweepOptions sweep_options(const SweepArgs& a) {
  sim::SweepOptions opt;
  opt.outdir = a.outdir;
  opt.scene_path = a.scene;
  opt.force = a.force;
  opt.resume = a.resume;
  opt.make_hooks = [](const sim::Params& p, const std::string& out) { return make_film_hooks(p, out); };
  opt.make_progress = [](std::ostream& run_log) { return progress_bar(run_log); };
  return opt;
}

// The line that says how variant v of n ended.
std::string variant_ended(std::size_t v, std::size_t n, const std::string& name, const sim::SweepRow& r) {
  std::ostringstream m;
  m << "magbeads sweep: [" << v + 1 << "/" << n << "] " << name << ": " << r.status;
  if (r.status != "ok")
    m << " (exit " << sim::recorded_exit_code(r.outcome) << (r.error.empty() ? "" : ": " + r.error) << ")";
  m << std::fixed << std::setprecision(1) << ", " << r.wall_s << " s\n";
  return m.str();
}

// One process's part of a sweep, step by step; rank 0 (the lead) speaks for all of them.
class SweepCommand {
 public:
  SweepCommand(const SweepArgs& a, std::ostream& err, const Ranks& ranks)
      : a_(a), err_(err), ranks_(ranks), lead_(ranks.rank() == 0), opt_(sweep_options(a)) {}

  bool lead() const { return lead_; }

  // The scene and the folder are both given; false, with the usage printed, when not.
  bool has_scene_and_outdir() const {
    if (!a_.scene.empty() && !a_.outdir.empty()) return true;
    if (lead_)
      err_ << "magbeads sweep: usage: magbeads sweep SCENE.yaml -o DIR [--set key=value]... [--threads N] [--force] "
              "[--resume]\n";
    return false;
  }

  // Every variant is validated before anything is written.
  bool load() {
    try {
      sw_ = a_.load ? a_.load(a_.scene, a_.sets) : sim::load_sweep(a_.scene, a_.sets);
    } catch (const sim::SceneError& e) {
      if (lead_)
        err_ << e.what() << "\nmagbeads: " << e.diagnostics.size() << " problem(s) in the sweep; nothing was written\n";
      return false;
    }
    return true;
  }

  // On rank 0, locks the folder for the rest of the process, checks it and makes it and its
  // logs/ (sim::open_sweep_outdir): exit_ok when done, else the exit code of the refusal (said
  // why).  The other ranks answer exit_ok and wait for rank 0's verdict.
  int prepare_outdir() const {
    if (!lead_) return exit_ok;
    std::string message;
    const sim::RunOutcome o = sim::open_sweep_outdir(sw_, opt_, message);
    if (o != sim::RunOutcome::ok) err_ << "magbeads sweep: " << message << "\n";
    return exit_code(o);
  }

  // Rank 0 says what is about to run, and where.
  void announce() const {
    if (!lead_) return;
    std::ostringstream m;
    m << "magbeads sweep: " << sw_.variants.size() << " variant(s) of " << a_.scene << " into " << a_.outdir;
    if (ranks_.size() > 1) m << " on " << ranks_.size() << " MPI ranks";
    m << "; each run's log is in " << (fs::path(a_.outdir) / "logs").string() << "/\n";
    err_ << m.str() << std::flush;
  }

  // Runs this rank's variants (v mod size == rank) until done or interrupted; returns their
  // rows, one JSON line each.
  std::string run_my_variants() {
    rows_ = sim::pending_rows(sw_);
    std::string mine;
    const std::size_t n = sw_.variants.size();
    for (std::size_t v = static_cast<std::size_t>(ranks_.rank()); v < n; v += static_cast<std::size_t>(ranks_.size())) {
      if (g_interrupted) break;
      mine += run_variant(v);
    }
    return mine;
  }

  // Rank 0: every rank's rows into the table, and the last word; returns the exit code.
  int finish(const std::vector<std::string>& parts) {
    collect_rows(parts);
    try {
      sim::write_sweep_table(sw_, rows_, opt_, ranks_.size());
    } catch (const sim::IoError& e) {
      err_ << "magbeads sweep: " << e.what() << "; the variants' folders are complete as their rows say: `--resume` "
           << "writes the table once " << e.remedy() << "\n";
      return exit_io;
    }
    const int code = exit_code(sim::sweep_outcome(rows_));
    print_totals();
    return code;
  }

 private:
  void say(const std::string& line) const {
    if (ranks_.size() > 1) err_ << "[rank " << ranks_.rank() << "] ";
    err_ << line << std::flush;
  }

  // Variant v into its folder and its log into logs/<name>.log; returns its row as JSON.
  std::string run_variant(std::size_t v) {
    const std::size_t n = sw_.variants.size();
    const std::string name = sw_.variants[v].name;
    say("magbeads sweep: [" + std::to_string(v + 1) + "/" + std::to_string(n) + "] " + name + " ...\n");
    std::ofstream log(fs::path(a_.outdir) / "logs" / (name + ".log"), a_.resume ? std::ios::app : std::ios::trunc);
    const sim::SweepRow r = sim::run_variant(sw_, v, opt_, log);
    say(variant_ended(v, n, name, r));
    rows_[v] = r;
    // One process keeps the table current after each variant (not yet run: pending); a table
    // that cannot be written now is written at the end, or reported there.
    if (ranks_.size() == 1) {
      try {
        sim::write_sweep_table(sw_, rows_, opt_, 1);
      } catch (const sim::IoError& e) {
        say("magbeads sweep: " + std::string(e.what()) + "\n");
      }
    }
    return sim::row_to_json(r) + "\n";
  }

  // The rows that every rank sent, each in its place.
  void collect_rows(const std::vector<std::string>& parts) {
    for (const auto& part : parts) {
      std::istringstream in(part);
      std::string line;
      while (std::getline(in, line))
        if (!line.empty()) {
          sim::SweepRow r = sim::row_from_json(line);
          rows_.at(static_cast<std::size_t>(r.index)) = std::move(r);
        }
    }
  }

  // How many variants ended well, failed or are left, and where the table is.
  void print_totals() const {
    int good = 0, failed = 0, left = 0, io = 0;
    for (const auto& r : rows_) {
      (r.status == "ok" ? good : (r.status == "failed" ? failed : left))++;
      io += r.outcome == sim::RunOutcome::io;
    }
    err_ << "magbeads sweep: " << good << " ok, " << failed << " failed";
    if (io) err_ << " (" << io << " by an I/O fault: --resume runs them again)";
    err_ << ", " << left << " not finished; table in " << (fs::path(a_.outdir) / "sweep.csv").string()
         << " and sweep.json" << (left || io ? "; continue with --resume" : "") << "\n";
  }

  const SweepArgs& a_;
  std::ostream& err_;
  const Ranks& ranks_;
  const bool lead_;
  const sim::SweepOptions opt_;
  sim::Sweep sw_;
  std::vector<sim::SweepRow> rows_;
};

}  // namespace

int cmd_sweep(const SweepArgs& a, std::ostream& err) {
  if (refuse_launch_without_mpi(err)) return app::exit_bad_input;
  Ranks ranks;
  SweepCommand sweep(a, err, ranks);
  if (!sweep.has_scene_and_outdir() || !sweep.load()) return app::exit_bad_input;
  if (const int code = ranks.broadcast(sweep.prepare_outdir()); code != app::exit_ok) return code;
  ranks.barrier();

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  sweep.announce();
  const std::vector<std::string> parts = ranks.gather(sweep.run_my_variants());
  return ranks.broadcast(sweep.lead() ? sweep.finish(parts) : app::exit_ok);
}

}  // namespace magbeads::app
