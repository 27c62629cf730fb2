#include "sim/run/sweep.hpp"

#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "sim/analysis/analysis.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/run/folder_lock.hpp"

namespace magbeads::sim {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The numbers of a row, by column name, in table order (the CSV's and the JSON's).
struct Column {
  const char* name;
  double SweepRow::*field;
};
const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"wall_s", &SweepRow::wall_s},
      {"beads", &SweepRow::beads},
      {"t_end_s", &SweepRow::t_end_s},
      {"epsilon", &SweepRow::epsilon},
      {"epsilon_err", &SweepRow::epsilon_err},
      {"epsilon_samples", &SweepRow::epsilon_samples},
      {"E_k_J", &SweepRow::e_k_J},
      {"E_m_J", &SweepRow::e_m_J},
      {"contacts", &SweepRow::contacts},
      {"wall_contacts", &SweepRow::wall_contacts},
      {"contact_pairs", &SweepRow::contact_pairs},
      {"d_z_over_a", &SweepRow::d_z_over_a},
      {"d_z_std_over_a", &SweepRow::d_z_std_over_a},
      {"d_rho_over_a", &SweepRow::d_rho_over_a},
      {"d_rho_std_over_a", &SweepRow::d_rho_std_over_a},
      {"chains", &SweepRow::chains},
      {"N_c", &SweepRow::n_c},
      {"N_c_std", &SweepRow::n_c_std},
      {"lid_fraction", &SweepRow::lid_fraction},
      {"stars", &SweepRow::stars},
      {"star_bead_fraction", &SweepRow::star_bead_fraction},
      {"upright_fraction", &SweepRow::upright_fraction},
      {"g_peak1_over_a", &SweepRow::g_peak1_over_a},
      {"g_peak2_over_a", &SweepRow::g_peak2_over_a},
      {"g_peak2_over_drho", &SweepRow::g_peak2_over_drho},
      {"g_peak_ratio", &SweepRow::g_peak_ratio},
      {"measures_samples", &SweepRow::measures_samples},
  };
  return c;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
double number(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : SweepRow::nan; }

// Shortest text that reads back as the same double; empty for NaN.
std::string exact(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

// RFC 4180 field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// epsilon's standard error: the window's rows cut into 10 consecutive blocks (fewer below
// 20 rows; none below 4), epsilon = <E_m>/<E_k> per block, the standard error of their mean.
// Blocks longer than the correlation time make the estimate honest for correlated rows.
double epsilon_block_error(const std::string& csv_path, double window) {
  std::ifstream f(csv_path);
  std::string line;
  if (!std::getline(f, line)) return SweepRow::nan;
  int it = -1, ik = -1, im = -1;
  {
    std::stringstream ss(line);
    std::string name;
    for (int c = 0; std::getline(ss, name, ','); ++c) {
      if (name == "t_s") it = c;
      if (name == "E_k_J") ik = c;
      if (name == "E_m_J") im = c;
    }
  }
  if (it < 0 || ik < 0 || im < 0) return SweepRow::nan;
  std::vector<std::array<double, 3>> rows;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::array<double, 3> r{};
    for (int c = 0; std::getline(ss, cell, ','); ++c) {
      if (c == it) r[0] = std::strtod(cell.c_str(), nullptr);
      if (c == ik) r[1] = std::strtod(cell.c_str(), nullptr);
      if (c == im) r[2] = std::strtod(cell.c_str(), nullptr);
    }
    rows.push_back(r);
  }
  if (rows.empty()) return SweepRow::nan;
  const double t0 = rows.back()[0] - window;
  std::vector<std::array<double, 3>> tail;
  for (const auto& r : rows)
    if (r[0] >= t0 - 1e-12) tail.push_back(r);
  const std::size_t n = tail.size();
  if (n < 4) return SweepRow::nan;
  const std::size_t nb = std::min<std::size_t>(10, n / 2);
  std::vector<double> eps;
  for (std::size_t b = 0; b < nb; ++b) {
    double ek = 0, em = 0;
    const std::size_t lo = b * n / nb, hi = (b + 1) * n / nb;
    for (std::size_t i = lo; i < hi; ++i) {
      ek += tail[i][1];
      em += tail[i][2];
    }
    if (!(ek > 0)) return SweepRow::nan;
    eps.push_back(em / ek);
  }
  double mean = 0;
  for (const double e : eps) mean += e;
  mean /= static_cast<double>(nb);
  double var = 0;
  for (const double e : eps) var += (e - mean) * (e - mean);
  return std::sqrt(var / static_cast<double>(nb * (nb - 1)));
}

SweepRow blank_row(const Sweep& sw, std::size_t index) {
  const SweepVariant& v = sw.variants.at(index);
  SweepRow r;
  r.index = static_cast<int>(index);
  r.variant = v.name;
  r.values = v.values;
  r.si = v.si;
  return r;
}

// How a finished run's summary.json names its end.
std::string summary_status(const fs::path& dir) {
  try {
    const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
    return j.value("status", "");
  } catch (const std::exception&) {
    return "";
  }
}

// How the run ended, from its summary.json: status and outcome, its error, wall time, N and
// the time reached.
void record_run_end(SweepRow& r, const nlohmann::json& j) {
  const std::string status = j.value("status", "");
  r.status = status == "ok" ? "ok" : status == "interrupted" ? "interrupted" : "failed";
  r.outcome = status == "ok"            ? RunOutcome::ok
              : status == "interrupted" ? RunOutcome::interrupted
                                        : RunOutcome::numerical;
  if (j.contains("error") && j["error"].is_string()) r.error = j["error"].get<std::string>();
  if (j.contains("performance")) r.wall_s = number(j["performance"].value("wall_time_s", nlohmann::json()));
  if (j.contains("parameters")) r.beads = number(j["parameters"].value("N", nlohmann::json()));
  if (j.contains("final") && j["final"].is_object()) r.t_end_s = number(j["final"].value("t_s", nlohmann::json()));
}

// The final state's contacts and the last window's energies.  j is not const: "final" is
// looked up with the operator[] that adds a missing key (a null, whose value() throws).
void record_energies(SweepRow& r, nlohmann::json& j) {
  const auto& fin = j["final"];
  r.contacts = number(fin.value("contacts", nlohmann::json()));
  r.wall_contacts = number(fin.value("wall_contacts", nlohmann::json()));
  if (j.contains("last_2s")) {
    const auto& avg = j["last_2s"];
    r.epsilon = number(avg.value("epsilon", nlohmann::json()));
    r.e_k_J = number(avg.value("E_k_J", nlohmann::json()));
    r.e_m_J = number(avg.value("E_m_J", nlohmann::json()));
    r.epsilon_samples = number(avg.value("samples", nlohmann::json()));
  }
}

// First-neighbour distances (none without a pair) and chains of the final snapshot; a is
// the bead diameter.
void record_structure(SweepRow& r, const Structure& st, double a) {
  r.contact_pairs = static_cast<double>(st.neighbours.pairs.size());
  if (st.distances.pairs > 0) {
    r.d_z_over_a = st.distances.dz / a;
    r.d_z_std_over_a = st.distances.dz_std / a;
    r.d_rho_over_a = st.distances.drho / a;
    r.d_rho_std_over_a = st.distances.drho_std / a;
  }
  r.chains = static_cast<double>(st.chain.count());
  r.n_c = st.chain.mean;
  r.n_c_std = st.chain.std_dev;
}

// The lid, stars and upright triangles: the run's window means (an, its summary's
// "analysis") when it has them, else snapshot s with sandpaper thickness xi.
void record_buckled(SweepRow& r, const nlohmann::json& an, const Snapshot& s, const Structure& st, double xi) {
  if (an.contains("structure") && an["structure"].is_object()) {
    const auto& w = an["structure"];
    r.lid_fraction = number(w.value("lid_fraction", nlohmann::json()));
    r.stars = number(w.value("stars", nlohmann::json()));
    r.star_bead_fraction = number(w.value("star_bead_fraction", nlohmann::json()));
    r.upright_fraction = number(w.value("upright_fraction", nlohmann::json()));
    r.measures_samples = number(w.value("samples", nlohmann::json()));
  } else {
    const BuckledMeasures m = buckled_measures(s, st.neighbours, st.chain, st.triangles, xi);
    r.lid_fraction = m.lid_fraction;
    r.stars = m.stars;
    r.star_bead_fraction = m.star_bead_fraction;
    r.upright_fraction = m.upright_fraction;
    r.measures_samples = 0.0;
  }
}

// The peaks of g(rho): the run's window means when it has them, else snapshot s.
void record_g_peaks(SweepRow& r, const nlohmann::json& an, const Snapshot& s, const Structure& st) {
  if (an.contains("g_rho") && an["g_rho"].is_object()) {
    const auto& w = an["g_rho"];
    r.g_peak1_over_a = number(w.value("g_peak1_over_a", nlohmann::json()));
    r.g_peak2_over_a = number(w.value("g_peak2_over_a", nlohmann::json()));
    r.g_peak2_over_drho = number(w.value("g_peak2_over_drho", nlohmann::json()));
    r.g_peak_ratio = number(w.value("g_peak_ratio", nlohmann::json()));
  } else {
    const GPeaks pk = g_peaks(pair_correlation(s), st.distances.pairs > 0 ? st.distances.drho : 0.0);
    const double a = s.diameter;
    r.g_peak1_over_a = pk.rho1 / a;
    r.g_peak2_over_a = pk.rho2 / a;
    r.g_peak2_over_drho = pk.rho2_over_drho();
    r.g_peak_ratio = pk.ratio();
  }
}

// The structure of the run's final snapshot in dir; r.error says why when it has none.
void record_final_snapshot(SweepRow& r, const nlohmann::json& j, const fs::path& dir, double xi) {
  try {
    Snapshot s = read_xyz((dir / "snapshots" / "final.xyz").string());
    const Structure st = annotate(s);
    record_structure(r, st, s.diameter);
    const nlohmann::json none;
    const nlohmann::json& an = j.contains("analysis") && j["analysis"].is_object() ? j["analysis"] : none;
    record_buckled(r, an, s, st, xi);
    record_g_peaks(r, an, s, st);
  } catch (const std::exception& e) {
    r.error = std::string("final snapshot: ") + e.what();
  }
}

}  // namespace

std::vector<SweepRow> pending_rows(const Sweep& sw) {
  std::vector<SweepRow> rows;
  for (std::size_t i = 0; i < sw.variants.size(); ++i) rows.push_back(blank_row(sw, i));
  return rows;
}

std::string check_sweep_outdir(const Sweep& sw, const SweepOptions& opt) {
  if (!opt.resume) return check_outdir(opt.outdir, opt.force);
  std::error_code ec;
  if (!fs::is_directory(opt.outdir, ec)) return "--resume: " + opt.outdir + " is not the folder of an earlier sweep";
  for (const auto& v : sw.variants) {
    const fs::path scene = fs::path(opt.outdir) / v.name / "scene.resolved.yaml";
    if (!fs::exists(scene, ec)) continue;
    // As run --resume: the thread count changes no result, every other key must be the run's.
    const auto diff = resume_differences(slurp(scene), resolved_yaml(v.params));
    if (!diff.empty()) {
      std::string keys;
      for (const auto& d : diff) keys += (keys.empty() ? "" : "; ") + d;
      return "--resume: variant " + v.name + " in " + opt.outdir +
             " was run with another scene (its scene.resolved.yaml differs: " + keys + "); resume with that scene";
    }
  }
  return "";
}

RunOutcome open_sweep_outdir(const Sweep& sw, const SweepOptions& opt, std::string& message) {
  const fs::path out(opt.outdir);
  std::error_code ec;
  try {
    // As run_scene(): a held folder is refused at once; the checks are made again under the lock.
    if (has_lock_file(opt.outdir)) lock_folder(opt.outdir);
    if (message = check_sweep_outdir(sw, opt); !message.empty()) return RunOutcome::bad_input;
    fs::create_directories(out, ec);
    if (ec) throw IoError("create the folder", opt.outdir, ec.value());
    lock_folder(opt.outdir);
    if (message = check_sweep_outdir(sw, opt); !message.empty()) return RunOutcome::bad_input;
    fs::create_directories(out / "logs", ec);
    if (ec) throw IoError("create the folder", (out / "logs").string(), ec.value());
  } catch (const FolderBusy& e) {
    message = e.what();
    return RunOutcome::bad_input;
  } catch (const IoError& e) {
    message = std::string(e.what()) + "; no variant was run: run again once " + e.remedy();
    return RunOutcome::io;
  }
  return RunOutcome::ok;
}

SweepRow measure_variant(const Sweep& sw, std::size_t index, const std::string& dir) {
  SweepRow r = blank_row(sw, index);
  const fs::path d(dir);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(slurp(d / "summary.json"));
  } catch (const std::exception& e) {
    r.status = "failed";
    r.outcome = RunOutcome::internal;
    r.error = "no readable summary.json in " + dir;
    return r;
  }
  record_run_end(r, j);
  if (r.status != "ok") return r;  // a failed state's observables would mislead
  record_energies(r, j);
  r.epsilon_err = epsilon_block_error((d / "observables.csv").string(), last_window);
  record_final_snapshot(r, j, d, sw.variants.at(index).params.cell.sandpaper_thickness);
  return r;
}

SweepRow run_variant(const Sweep& sw, std::size_t index, const SweepOptions& opt, std::ostream& run_log) {
  const SweepVariant& v = sw.variants.at(index);
  const fs::path dir = fs::path(opt.outdir) / v.name;
  RunOptions ro;
  ro.outdir = dir.string();
  ro.force = opt.force;
  ro.scene_path = opt.scene_path;
  if (opt.make_hooks) ro.make_hooks = [&](const std::string& out) { return opt.make_hooks(v.params, out); };
  if (opt.make_progress) ro.progress = opt.make_progress(run_log);
  std::error_code ec;
  if (opt.resume) {
    const std::string status = summary_status(dir);
    if (fs::exists(dir / "checkpoint.bin", ec)) {
      ro.resume = true;  // unfinished: continue it bit for bit
    } else if (status == "ok" || status == "numerical failure") {
      return measure_variant(sw, index, dir.string());  // finished: keep it
    } else {
      ro.force = true;  // never reached a checkpoint: run it again
    }
  }
  const auto start = std::chrono::steady_clock::now();
  RunOutcome outcome = RunOutcome::internal;
  std::string error, why;
  try {
    outcome = run_scene(v.params, ro, run_log, &why);
  } catch (const std::exception& e) {
    error = e.what();
    run_log << "magbeads: internal error: " << e.what() << "\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  SweepRow r;
  if (outcome == RunOutcome::ok || outcome == RunOutcome::numerical || outcome == RunOutcome::interrupted) {
    r = measure_variant(sw, index, dir.string());
  } else {
    r = blank_row(sw, index);
    r.status = "failed";
    // An I/O fault or a folder in use says why; a refused scene or folder, in the run's log.
    r.error = !error.empty() ? error : !why.empty() ? why : "the run refused to start (see logs/" + v.name + ".log)";
  }
  r.outcome = outcome;
  if (outcome != RunOutcome::ok && r.status == "ok") r.status = "failed";
  r.wall_s = wall;
  return r;
}

std::string row_to_json(const SweepRow& r) {
  nlohmann::json j;
  j["index"] = r.index;
  j["variant"] = r.variant;
  j["values"] = r.values;
  nlohmann::json si = nlohmann::json::array();
  for (const double x : r.si) si.push_back(number(x));
  j["si"] = si;
  j["status"] = r.status;
  j["exit_code"] = recorded_exit_code(r.outcome);
  j["error"] = r.error;
  for (const auto& c : columns()) j[c.name] = number(r.*c.field);
  return j.dump();
}

SweepRow row_from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  SweepRow r;
  r.index = j.at("index").get<int>();
  r.variant = j.at("variant").get<std::string>();
  r.values = j.at("values").get<std::vector<std::string>>();
  for (const auto& x : j.at("si")) r.si.push_back(number(x));
  r.status = j.at("status").get<std::string>();
  r.outcome = outcome_of_exit_code(j.at("exit_code").get<int>());
  r.error = j.at("error").get<std::string>();
  for (const auto& c : columns()) r.*c.field = number(j.at(c.name));
  return r;
}

void write_sweep_table(const Sweep& sw, const std::vector<SweepRow>& rows, const SweepOptions& opt, int ranks) {
  // sweep.csv: variant, the swept keys (SI numbers, or the value as written), status,
  // exit_code, error, then the numbers.
  std::string csv = "variant";
  for (const auto& k : sw.keys) {
    csv += ',';
    csv += csv_field(k);
  }
  csv += ",status,exit_code,error";
  for (const auto& c : columns()) {
    csv += ',';
    csv += c.name;
  }
  csv += "\n";
  nlohmann::json jrows = nlohmann::json::array();
  for (const SweepRow& r : rows) {
    csv += csv_field(r.variant);
    for (std::size_t k = 0; k < sw.keys.size(); ++k) {
      const double si = k < r.si.size() ? r.si[k] : SweepRow::nan;
      csv += ',';
      csv += std::isfinite(si) ? exact(si) : csv_field(k < r.values.size() ? r.values[k] : "");
    }
    for (const std::string& cell : {r.status, std::to_string(recorded_exit_code(r.outcome)), csv_field(r.error)}) {
      csv += ',';
      csv += cell;
    }
    for (const auto& c : columns()) {
      csv += ',';
      csv += exact(r.*c.field);
    }
    csv += "\n";
    jrows.push_back(nlohmann::json::parse(row_to_json(r)));
  }
  nlohmann::json j;
  j["scene"] = opt.scene_path;
  j["keys"] = sw.keys;
  j["order"] = "Cartesian product of the swept values, the first key varying slowest";
  j["variants"] = sw.variants.size();
  j["ranks"] = ranks;
  j["rows"] = jrows;
  const fs::path out(opt.outdir);
  write_file_atomic((out / "sweep.csv").string(), csv);
  write_file_atomic((out / "sweep.json").string(), j.dump(2) + "\n");
}

int recorded_exit_code(const std::optional<RunOutcome>& outcome) { return outcome ? exit_code(*outcome) : -1; }

RunOutcome sweep_outcome(const std::vector<SweepRow>& rows) {
  bool failed = false, unfinished = false, io = false;
  for (const auto& r : rows) {
    if (r.status == "interrupted" || r.status == "pending")
      unfinished = true;
    else if (r.outcome == RunOutcome::io)
      io = true;
    else if (r.status != "ok")
      failed = true;
  }
  return unfinished ? RunOutcome::interrupted : io ? RunOutcome::io : failed ? RunOutcome::numerical : RunOutcome::ok;
}

}  // namespace magbeads::sim
