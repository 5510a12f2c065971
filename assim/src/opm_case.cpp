#include "assim/opm_case.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "assim/random.hpp"
#include "common/error.hpp"
#include "common/fs.hpp"
#include "common/h5.hpp"
#include "common/summary.hpp"
#include "common/version.hpp"
#include "flow/opm.hpp"

namespace fs = std::filesystem;

namespace assim {

namespace {
using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<double> flat(const Mat& m) {
  return {m.data(), m.data() + m.size()};
}
std::vector<double> flat_rows(const Mat& m) {
  RowMat r = m;
  return {r.data(), r.data() + r.size()};
}
Mat unflat(const std::vector<double>& v, Eigen::Index rows, Eigen::Index cols) {
  if (static_cast<Eigen::Index>(v.size()) != rows * cols)
    throw common::RunError("checkpoint: dataset of unexpected size");
  return Eigen::Map<const Mat>(v.data(), rows, cols);
}
Mat unflat_rows(const std::vector<double>& v, Eigen::Index rows, Eigen::Index cols) {
  if (static_cast<Eigen::Index>(v.size()) != rows * cols)
    throw common::RunError("checkpoint: dataset of unexpected size");
  return Eigen::Map<const RowMat>(v.data(), rows, cols);
}
std::string resolve(const std::string& dir, const std::string& f) {
  if (f.empty() || fs::path(f).is_absolute()) return f;
  return (fs::path(dir) / f).string();
}
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}
double rms_sd(const Mat& sim, const Mat& obs, const Vec& sd) {  // rows = steps, cols = keys
  const Mat e = (sim - obs).array().rowwise() / sd.transpose().array();
  return std::sqrt(e.squaredNorm() / static_cast<double>(e.size()));
}
}  // namespace

const common::Schema& opm_schema() {
  static const common::Schema schema = [] {
    common::Schema s;
    s.choice("forward", {"opm"}, std::nullopt, "OPM Flow members (this key set).").required = true;
    s.integer("seed", 1, "Seed of the prior and the perturbations.");
    s.string("deck", std::nullopt, "Eclipse deck (.DATA), relative to this file.").required = true;
    s.string("deck_help", "",
             "Added to the error when the deck is missing (e.g. where to get it).");
    s.section("flow", "The simulator.");
    s.string("flow.executable", "flow", "OPM Flow (looked up on PATH).");
    s.string("flow.args", "", "Extra arguments, separated by spaces (no shell).");
    s.section("parameters", "m = ln of permeability multipliers per layer group.");
    s.string("parameters.layers", "",
             "Layer groups 'a:b; c; ...' (1-based, each one parameter); empty: every layer of "
             "DIMENS its own.");
    s.string("parameters.keywords", "PERMX,PERMY,PERMZ", "Arrays the multiplier applies to.");
    s.number("parameters.ln_mean", 0.0, "Prior mean of ln(multiplier).");
    s.number("parameters.ln_sd", 0.5, "Prior sd of ln(multiplier) (> 0).");
    s.section("truth", "Synthetic truth.");
    s.boolean("truth.enabled", true, "Observations from the truth (the only source here).");
    s.integer("truth.seed", 1001, "Seed of the truth's multipliers and the measurement noise.");
    s.string("truth.ln_multipliers", "",
             "The truth's ln multipliers 'a,b,...' (one per group); empty: drawn from the prior.");
    s.list("data", "Summary vectors at the report steps.");
    s.string("data[].key", std::nullopt, "Summary key, e.g. WBHP:PRODU2.").required = true;
    s.number("data[].sd", std::nullopt, "Measurement error sd in the deck's units (> 0).")
        .required = true;
    s.section("schedule", "Report steps of the deck.");
    s.integer("schedule.report_steps", 12, "Report steps with data (assimilated).").min = 1;
    s.integer("schedule.forecast_steps", 0, "Further report steps predicted after.").min = 0;
    s.section("ensemble", "Ensemble.");
    s.integer("ensemble.members", 20, "Members N (>= 2).");
    auto& mf = s.number("ensemble.min_member_fraction", 0.8,
                        "The run stops when fewer than this fraction of members remain.");
    mf.min = 0;
    mf.max = 1;
    s.section("update", "ES-MDA from time zero, or a sequential EnKF with restarts.");
    s.choice("update.method", {"esmda", "enkf"}, "esmda",
             "esmda: every member re-run from time zero per assimilation; enkf: cycles of "
             "update.cycle_steps report steps, members restarting from their updated "
             "pressure and saturations.");
    s.integer("update.cycle_steps", 1,
              "enkf: report steps per cycle (schedule.report_steps a multiple of it).")
        .min = 1;
    s.integer("update.esmda_iterations", 4, "Assimilations Na (alpha_i = Na).").min = 1;
    s.string("update.esmda_alphas", "", "Inflation factors 'a1,a2,...' (sum 1/alpha = 1).");
    s.choice("update.solve", {"auto", "exact", "svd"}, "auto", "As for the ch7 keys.");
    auto& en = s.number("update.svd_energy", 0.99, "Fraction of sum sigma^2 kept by svd.");
    en.min = 0;
    en.min_exclusive = true;
    en.max = 1;
    s.section("queue", "Where members run.");
    s.choice("queue.kind", {"local", "slurm", "inline"}, "local",
             "local process pool, Slurm job arrays, or inline (in the driver).");
    s.integer("queue.width", 0, "local: concurrent members; 0 = cores.").min = 0;
    s.integer("queue.retries", 1, "Extra attempts for a failed member.").min = 0;
    s.quantity("queue.timeout", common::dim::kTime, "0 s", "Per attempt; 0 = none.").min = 0;
    s.string("queue.partition", "", "slurm: partition (empty: default).");
    return s;
  }();
  return schema;
}

bool is_opm_case_text(const std::string& text) {
  static const std::regex re(R"((^|\n)forward:[ \t]*['"]?opm['"]?[ \t]*(#[^\n]*)?(\r?\n|$))");
  return std::regex_search(text, re);
}

bool is_opm_case_file(const std::string& path) {
  try {
    return is_opm_case_text(common::read_file(path));
  } catch (const std::exception&) {
    return false;
  }
}

OpmCase load_opm_case_text(const std::string& text, const std::string& name,
                           const std::string& dir) {
  const common::Config c = common::Config::load_string(text, name, opm_schema());
  OpmCase k;
  k.file = name;
  k.dir = dir;
  k.text = text;
  k.seed = c.integer("seed");
  k.deck = resolve(dir, c.string("deck"));
  if (!fs::is_regular_file(k.deck)) {
    std::string msg = "Eclipse deck not found at '" + k.deck + "' (expected a .DATA file)";
    const std::string help = c.string("deck_help");
    if (!help.empty()) msg += ": " + help;
    throw c.error("deck", msg);
  }
  std::vector<int> dims;
  try {
    dims = flow::opm::deck_dimensions(k.deck);
  } catch (const common::InputError& e) {
    throw c.error("deck", e.what());
  }
  k.nx = dims[0];
  k.ny = dims[1];
  k.nz = dims[2];
  k.flow_exe = c.string("flow.executable");
  k.flow_args = split(c.string("flow.args"), ' ');
  const std::string layers = c.string("parameters.layers");
  if (split(layers, ';').empty()) {
    for (int l = 1; l <= k.nz; ++l) k.groups.push_back({l});
  } else {
    std::set<int> seen;
    for (const auto& item : split(layers, ';')) {
      std::vector<int> g;
      try {
        const auto colon = item.find(':');
        const int a = std::stoi(item.substr(0, colon));
        const int b = colon == std::string::npos ? a : std::stoi(item.substr(colon + 1));
        if (a < 1 || b > k.nz || a > b) throw std::out_of_range("layer");
        for (int l = a; l <= b; ++l) {
          if (!seen.insert(l).second) throw std::out_of_range("twice");
          g.push_back(l);
        }
      } catch (const std::exception&) {
        throw c.error("parameters.layers",
                      fmt::format("bad group '{}': expected 'a:b' or 'a' with 1 <= a <= b <= {} "
                                  "(NZ of the deck), each layer in one group",
                                  item, k.nz));
      }
      k.groups.push_back(g);
    }
  }
  k.keywords = split(c.string("parameters.keywords"), ',');
  if (k.keywords.empty()) throw c.error("parameters.keywords", "expected e.g. 'PERMX,PERMY,PERMZ'");
  k.ln_mean = c.number("parameters.ln_mean");
  k.ln_sd = c.number("parameters.ln_sd");
  if (!(k.ln_sd > 0))
    throw c.error("parameters.ln_sd",
                  fmt::format("must be > 0 (a standard deviation), got {}", k.ln_sd));
  k.truth_enabled = c.boolean("truth.enabled");
  if (!k.truth_enabled)
    throw c.error("truth.enabled",
                  "OPM cases take their observations from a synthetic truth only (true)");
  k.truth_seed = c.integer("truth.seed");
  for (const auto& v : split(c.string("truth.ln_multipliers"), ',')) {
    try {
      k.truth_ln.push_back(std::stod(v));
    } catch (const std::exception&) {
      throw c.error("truth.ln_multipliers", "expected numbers 'a,b,...', got '" + v + "'");
    }
  }
  if (!k.truth_ln.empty() && k.truth_ln.size() != k.groups.size())
    throw c.error("truth.ln_multipliers",
                  fmt::format("{} values, expected one per layer group ({})", k.truth_ln.size(),
                              k.groups.size()));
  if (c.list_size("data") == 0) throw c.error("data", "at least one summary key is needed");
  for (std::size_t i = 0; i < c.list_size("data"); ++i) {
    OpmDatum d;
    d.key = c.string(fmt::format("data[{}].key", i));
    d.sd = c.number(fmt::format("data[{}].sd", i));
    if (!(d.sd > 0))
      throw c.error(fmt::format("data[{}].sd", i), "must be > 0 (a standard deviation)");
    for (const auto& o : k.data)
      if (o.key == d.key) throw c.error(fmt::format("data[{}].key", i), "duplicate " + d.key);
    k.data.push_back(d);
  }
  k.report_steps = static_cast<int>(c.integer("schedule.report_steps"));
  k.forecast_steps = static_cast<int>(c.integer("schedule.forecast_steps"));
  k.members = static_cast<int>(c.integer("ensemble.members"));
  if (k.members < 2)
    throw c.error("ensemble.members",
                  fmt::format("an ensemble needs at least 2 members, got {}", k.members));
  k.min_member_fraction = c.number("ensemble.min_member_fraction");
  const std::string alphas = c.string("update.esmda_alphas");
  if (split(alphas, ',').empty()) {
    const Vec a = esmda_alphas(static_cast<int>(c.integer("update.esmda_iterations")));
    k.alphas.assign(a.data(), a.data() + a.size());
  } else {
    double inv = 0;
    for (const auto& v : split(alphas, ',')) {
      double a = 0;
      try {
        a = std::stod(v);
      } catch (const std::exception&) {
        throw c.error("update.esmda_alphas", "expected numbers 'a1,a2,...', got '" + v + "'");
      }
      if (!(a >= 1)) throw c.error("update.esmda_alphas", "each alpha must be >= 1");
      k.alphas.push_back(a);
      inv += 1 / a;
    }
    if (std::abs(inv - 1) > 1e-6)
      throw c.error("update.esmda_alphas", fmt::format("sum of 1/alpha must be 1, got {}", inv));
  }
  k.analysis.solve = c.string("update.solve");
  k.analysis.svd_energy = c.number("update.svd_energy");
  k.method = c.string("update.method");
  k.cycle_steps = static_cast<int>(c.integer("update.cycle_steps"));
  if (k.sequential() && k.report_steps % k.cycle_steps != 0)
    throw c.error("update.cycle_steps",
                  fmt::format("schedule.report_steps ({}) must be a multiple of it ({})",
                              k.report_steps, k.cycle_steps));
  const std::string qk = c.string("queue.kind");
  k.inline_runs = qk == "inline";
  k.queue.kind = k.inline_runs ? "local" : qk;
  k.queue.width = static_cast<int>(c.integer("queue.width"));
  k.queue.retries = static_cast<int>(c.integer("queue.retries"));
  k.queue.timeout_s = c.quantity("queue.timeout");
  k.queue.partition = c.string("queue.partition");
  return k;
}

OpmCase load_opm_case(const std::string& path) {
  std::string text;
  try {
    text = common::read_file(path);
  } catch (const std::exception& e) {
    throw common::InputError(common::Location{path, 0}, "", e.what());
  }
  const std::string dir = fs::path(path).parent_path().string();
  return load_opm_case_text(text, path, dir.empty() ? "." : dir);
}

void write_member_deck(const OpmCase& c, const Eigen::VectorXd& m, int steps,
                       const std::string& out_deck) {
  if (m.size() != c.parameters()) throw common::RunError("member: wrong number of parameters");
  std::string grid = "-- fracpipe assim: ln(multiplier) per layer group\nMULTIPLY\n";
  for (int g = 0; g < c.parameters(); ++g)
    for (int layer : c.groups[g])
      for (const auto& kw : c.keywords)
        grid += fmt::format(" '{}' {:.17g} 1 {} 1 {} {} {} /\n", kw, std::exp(m(g)), c.nx, c.ny,
                            layer, layer);
  grid += "/";
  flow::opm::DeckEdit edit;
  edit.grid_append = grid;
  edit.report_steps = steps;
  flow::opm::write_edited_deck(c.deck, out_deck, edit);
}

namespace {
bool deck_keyword(const std::string& line, std::string& name) {
  if (line.empty() || !(line[0] >= 'A' && line[0] <= 'Z')) return false;
  std::string t = line.substr(0, line.find("--"));
  const auto e = t.find_last_not_of(" \t\r");
  t = e == std::string::npos ? "" : t.substr(0, e + 1);
  if (t.empty() || t.size() > 8) return false;
  for (char ch : t)
    if (!(std::isupper(static_cast<unsigned char>(ch)) ||
          std::isdigit(static_cast<unsigned char>(ch)) || ch == '_'))
      return false;
  name = t;
  return true;
}
bool is_section_name(const std::string& n) {
  return n == "RUNSPEC" || n == "GRID" || n == "EDIT" || n == "PROPS" || n == "REGIONS" ||
         n == "SOLUTION" || n == "SUMMARY" || n == "SCHEDULE";
}
// Unified restart output at every report step: UNIFOUT in RUNSPEC, RPTRST 'BASIC=2' first
// in SCHEDULE, the deck's own RPTRST records in SCHEDULE dropped.
void request_restart_output(const std::string& path) {
  std::istringstream in(common::read_file(path));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  bool unifout = false;
  std::string section;
  for (const auto& l : lines) {
    std::string n;
    if (!deck_keyword(l, n)) continue;
    if (is_section_name(n)) section = n;
    if (section == "RUNSPEC" && n == "UNIFOUT") unifout = true;
  }
  std::string out;
  section.clear();
  bool skipping = false;
  for (const auto& l : lines) {
    std::string n;
    const bool kw = deck_keyword(l, n);
    if (skipping) {  // until the record's '/'
      if (l.substr(0, l.find("--")).find('/') != std::string::npos) skipping = false;
      continue;
    }
    if (kw && is_section_name(n)) section = n;
    if (kw && section == "SCHEDULE" && n == "RPTRST") {
      skipping = true;
      continue;
    }
    out += l + "\n";
    if (kw && n == "RUNSPEC" && !unifout) out += "UNIFOUT\n";
    if (kw && n == "SCHEDULE") out += "RPTRST\n 'BASIC=2' /\n";
  }
  common::write_file_atomic(path, out);
}
}  // namespace

void write_member_deck(const OpmCase& c, const Eigen::VectorXd& m, int start, int steps,
                       const flow::opm::CellState* state, const std::string& out_deck) {
  if (start < 0 || steps < 1) throw common::RunError("member: bad report step range");
  if (start > 0 && !state) throw common::RunError("member: a restart needs a state");
  const std::string edited = start > 0 ? out_deck + ".full" : out_deck;
  write_member_deck(c, m, start + steps, edited);
  request_restart_output(edited);
  if (start == 0) return;
  flow::opm::CellState s = *state;
  s.report_step = start;
  s.time_days = 0;  // the state may come from a restarted run (its TIME counts from there)
  flow::opm::write_restart_deck(edited, out_deck, s);
  fs::remove(edited);
}

OpmRun opm_forward_from(const OpmCase& c, const Eigen::VectorXd& m, int start, int steps,
                        const flow::opm::CellState* state, const std::string& dir) {
  fs::create_directories(dir);
  const std::string deck = (fs::path(dir) / "MEMBER.DATA").string();
  write_member_deck(c, m, start, steps, state, deck);
  const std::string out = (fs::path(dir) / "out").string();
  if (fs::exists(out)) fs::remove_all(out);
  const auto run = flow::opm::run_flow(deck, out, c.flow_args, c.flow_exe);
  OpmRun r;
  r.seconds = run.seconds;
  const flow::opm::Summary s(run.summary);
  const auto time = s.get_report("TIME");
  std::vector<std::size_t> rows;  // report steps after the run's time 0
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] > 0) rows.push_back(i);
  if (static_cast<int>(rows.size()) < steps)
    throw common::RunError(fmt::format("{}: {} report steps in the summary, {} expected (log {})",
                                       run.summary, rows.size(), steps, run.log));
  r.data.resize(steps, c.keys());
  for (int k = 0; k < c.keys(); ++k) {
    const auto v = s.get_report(c.data[k].key);
    for (int i = 0; i < steps; ++i) r.data(i, k) = v.at(rows[i]);
  }
  if (!r.data.allFinite()) throw common::RunError(run.summary + ": non-finite summary values");
  r.state = flow::opm::read_restart_state(run.summary, steps);
  r.state.report_step = start + steps;
  for (const auto* v : {&r.state.pressure, &r.state.swat, &r.state.sgas, &r.state.rs})
    for (double x : *v)
      if (!std::isfinite(x)) throw common::RunError(run.summary + ": non-finite restart state");
  return r;
}

Eigen::MatrixXd opm_forward(const OpmCase& c, const Eigen::VectorXd& m, int steps,
                            const std::string& dir) {
  fs::create_directories(dir);
  const std::string deck = (fs::path(dir) / "MEMBER.DATA").string();
  write_member_deck(c, m, steps, deck);
  const std::string out = (fs::path(dir) / "out").string();
  if (fs::exists(out)) fs::remove_all(out);
  const auto run = flow::opm::run_flow(deck, out, c.flow_args, c.flow_exe);
  const flow::opm::Summary s(run.summary);
  const auto time = s.get_report("TIME");
  std::vector<std::size_t> rows;  // report steps after time 0
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] > 0) rows.push_back(i);
  if (static_cast<int>(rows.size()) < steps)
    throw common::RunError(fmt::format("{}: {} report steps in the summary, {} expected (log {})",
                                       run.summary, rows.size(), steps, run.log));
  Mat d(steps, c.keys());
  for (int k = 0; k < c.keys(); ++k) {
    const auto v = s.get_report(c.data[k].key);
    for (int r = 0; r < steps; ++r) d(r, k) = v.at(rows[r]);
  }
  if (!d.allFinite()) throw common::RunError(run.summary + ": non-finite summary values");
  return d;
}

namespace {
const char* const kStateArrays[] = {"PRESSURE", "SWAT", "SGAS", "RS"};
std::vector<double>* state_array(flow::opm::CellState& s, int a) {
  switch (a) {
    case 0:
      return &s.pressure;
    case 1:
      return &s.swat;
    case 2:
      return &s.sgas;
    default:
      return &s.rs;
  }
}
void write_state(common::H5Writer& w, flow::opm::CellState s) {
  for (int a = 0; a < 4; ++a)
    if (!state_array(s, a)->empty())
      w.write(std::string("/state/") + kStateArrays[a], *state_array(s, a));
}
flow::opm::CellState read_state(common::H5Reader& r) {
  flow::opm::CellState s;
  for (int a = 0; a < 4; ++a)
    if (r.exists(std::string("/state/") + kStateArrays[a]))
      *state_array(s, a) = r.read_double(std::string("/state/") + kStateArrays[a]);
  return s;
}
}  // namespace

int opm_member_main(const std::string& dir) {
  try {
    std::string case_path, case_dir;
    Vec m;
    int steps = 0, start = 0;
    bool sequential = false;
    flow::opm::CellState state;
    {
      common::H5Reader r(dir + "/input.h5");
      const auto v = r.read_double("/ln_multipliers");
      m = Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size()));
      case_path = r.read_string_attribute("/", "case");
      case_dir = r.read_string_attribute("/", "case_dir");
      steps = static_cast<int>(r.read_int_attribute("/", "steps"));
      if (r.exists("/start")) {  // a sequential EnKF member
        sequential = true;
        start = static_cast<int>(r.read_int("/start").at(0));
        if (start > 0) state = read_state(r);
      }
    }
    const OpmCase c = load_opm_case_text(common::read_file(case_path), case_path, case_dir);
    Mat d;
    flow::opm::CellState end;
    if (sequential) {
      OpmRun run = opm_forward_from(c, m, start, steps, start > 0 ? &state : nullptr, dir);
      d = run.data;
      end = std::move(run.state);
    } else {
      d = opm_forward(c, m, steps, dir);
    }
    const std::string path = dir + "/output.h5";
    {
      common::H5Writer w(path + ".tmp");
      w.write("/data", flat_rows(d), static_cast<std::size_t>(d.cols()));
      if (sequential) write_state(w, end);
      w.close();
    }
    fs::rename(path + ".tmp", path);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "assim member " << dir << ": " << e.what() << "\n";
    return 1;
  }
}

namespace {

struct Failure {
  int member = 0, iteration = 0, exit_code = 0;
  std::string stage, log, message;
};

class OpmDriver {
 public:
  OpmDriver(OpmCase c, std::string dir, std::string exe)
      : c_(std::move(c)), dir_(std::move(dir)), exe_(std::move(exe)), ck_(dir_ + "/checkpoint") {}

  void start() {
    fs::create_directories(ck_ + "/iterations");
    common::write_file_atomic(ck_ + "/case.yaml", c_.text);
    common::write_json_atomic(ck_ + "/meta.json", {{"forward", "opm"},
                                                   {"case_file", fs::absolute(c_.file).string()},
                                                   {"case_dir", fs::absolute(c_.dir).string()},
                                                   {"version", common::version()},
                                                   {"seed", c_.seed}});
    const int P = c_.parameters(), T = c_.report_steps + c_.forecast_steps;
    // Truth and its noisy observations.
    Vec truth(P);
    if (!c_.truth_ln.empty()) {
      truth = Eigen::Map<const Vec>(c_.truth_ln.data(), P);
    } else {
      Rng rng(
          {static_cast<std::uint64_t>(c_.truth_seed), static_cast<std::uint64_t>(Stream::kTruth)});
      truth = (c_.ln_sd * rng.normal_matrix(P, 1)).col(0).array() + c_.ln_mean;
    }
    spdlog::info("truth: running {} report steps", T);
    const Mat clean = opm_forward(c_, truth, T, fs::absolute(dir_ + "/runs/truth").string());
    Rng noise({static_cast<std::uint64_t>(c_.truth_seed),
               static_cast<std::uint64_t>(Stream::kObservationNoise)});
    const Mat obs =
        clean +
        (noise.normal_matrix(T, c_.keys()).array().rowwise() * sd().transpose().array()).matrix();
    {
      common::H5Writer w(ck_ + "/truth.h5.tmp");
      w.write("/ln_multipliers", flat(truth));
      w.write("/data", flat_rows(clean), c_.keys());
      w.write("/observed", flat_rows(obs), c_.keys());
      w.close();
    }
    fs::rename(ck_ + "/truth.h5.tmp", ck_ + "/truth.h5");
    Rng rng({static_cast<std::uint64_t>(c_.seed), static_cast<std::uint64_t>(Stream::kPrior)});
    m_ = (c_.ln_sd * rng.normal_matrix(P, c_.members)).array() + c_.ln_mean;
    alive_.assign(c_.members, 1);
    next_ = 0;
    save_state();
  }

  void load() {
    common::H5Reader r(ck_ + "/state.h5");
    next_ = static_cast<int>(r.read_int_attribute("/", "next_iteration"));
    m_ = unflat(r.read_double("/ln_multipliers"), c_.parameters(), c_.members);
    alive_.clear();
    for (auto a : r.read_int("/alive")) alive_.push_back(static_cast<int>(a));
    if (r.exists("/state")) {
      cells_ = static_cast<int>(r.read_int_attribute("/", "cells"));
      arrays_.clear();
      for (auto a : r.read_int("/state_arrays")) arrays_.push_back(static_cast<int>(a));
      S_ = unflat(r.read_double("/state"), static_cast<Eigen::Index>(arrays_.size()) * cells_,
                  c_.members);
    }
    const auto j = nlohmann::json::parse(common::read_file(ck_ + "/failed.json"));
    for (const auto& f : j)
      failures_.push_back(
          Failure{f["member"], f["iteration"], f["exit_code"], f["stage"], f["log"], f["message"]});
  }

  nlohmann::json run() {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = next_; i < c_.analyses(); ++i) {
      if (c_.sequential())
        cycle(i);
      else
        iteration(i);
      next_ = i + 1;
      save_state();
    }
    return finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }

 private:
  Vec sd() const {
    Vec s(c_.keys());
    for (int k = 0; k < c_.keys(); ++k) s(k) = c_.data[k].sd;
    return s;
  }

  std::string member_dir(int j) const {
    return fs::absolute(fmt::format("{}/members/{}", dir_, j)).string();
  }

  // Member j's updated state (enkf), unpacked from S_.
  flow::opm::CellState member_state(int j) const {
    flow::opm::CellState st;
    for (std::size_t a = 0; a < arrays_.size(); ++a) {
      const Vec v = S_.col(j).segment(static_cast<Eigen::Index>(a) * cells_, cells_);
      state_array(st, arrays_[a])->assign(v.data(), v.data() + v.size());
    }
    return st;
  }

  // Runs the alive members, from time zero (start < 0: ES-MDA, or start 0) or from their
  // updated states at report step `start` (enkf); failed ones are marked dead. With
  // `states`, the members' states at the end of the run.
  std::vector<Mat> forward(int steps, int iteration, const std::string& stage, int start = -1,
                           std::vector<flow::opm::CellState>* states = nullptr) {
    if (states) states->assign(c_.members, {});
    std::vector<int> ids;
    for (int j = 0; j < c_.members; ++j)
      if (alive_[j]) ids.push_back(j);
    std::vector<Mat> out(c_.members);
    std::vector<JobOutcome> outcomes(ids.size());
    if (c_.inline_runs) {
      for (std::size_t i = 0; i < ids.size(); ++i) {
        outcomes[i].name = fmt::format("member-{}", ids[i]);
        try {
          if (start >= 0) {
            const auto st = start > 0 ? member_state(ids[i]) : flow::opm::CellState{};
            OpmRun r = opm_forward_from(c_, m_.col(ids[i]), start, steps, start > 0 ? &st : nullptr,
                                        member_dir(ids[i]));
            out[ids[i]] = r.data;
            if (states) (*states)[ids[i]] = std::move(r.state);
          } else {
            out[ids[i]] = opm_forward(c_, m_.col(ids[i]), steps, member_dir(ids[i]));
          }
          outcomes[i].ok = true;
        } catch (const std::exception& e) {
          outcomes[i].exit_code = 1;
          outcomes[i].message = e.what();
        }
      }
    } else {
      const std::string case_yaml = fs::absolute(ck_ + "/case.yaml").string();
      std::vector<Job> jobs;
      for (int j : ids) {
        const std::string md = member_dir(j);
        fs::create_directories(md);
        {
          common::H5Writer w(md + "/input.h5.tmp");
          w.write("/ln_multipliers", flat(Vec(m_.col(j))));
          w.attribute("/", "case", case_yaml);
          w.attribute("/", "case_dir", fs::absolute(c_.dir).string());  // relative paths
          w.attribute("/", "steps", static_cast<std::int64_t>(steps));
          if (start >= 0) {
            w.write("/start", std::vector<std::int64_t>{start});
            if (start > 0) write_state(w, member_state(j));
          }
          w.close();
        }
        fs::rename(md + "/input.h5.tmp", md + "/input.h5");
        fs::remove(md + "/output.h5");
        Job job;
        job.name = fmt::format("member-{}", j);
        job.argv = {exe_, "member", md};
        job.workdir = md;
        job.log = md + "/member.log";
        job.env = {{"OMP_NUM_THREADS", "1"}};
        jobs.push_back(job);
      }
      if (!queue_) queue_ = make_queue(c_.queue);
      outcomes = queue_->run(jobs);
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (!outcomes[i].ok) continue;
        try {
          common::H5Reader r(member_dir(ids[i]) + "/output.h5");
          out[ids[i]] = unflat_rows(r.read_double("/data"), steps, c_.keys());
          if (states) (*states)[ids[i]] = read_state(r);
        } catch (const std::exception& e) {
          outcomes[i].ok = false;
          outcomes[i].message = e.what();
        }
      }
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (outcomes[i].ok) continue;
      alive_[ids[i]] = 0;
      spdlog::warn("member {} failed ({}); left out: {}", ids[i], stage, outcomes[i].message);
      failures_.push_back(Failure{ids[i], iteration, outcomes[i].exit_code, stage, outcomes[i].log,
                                  outcomes[i].message});
    }
    const int alive = static_cast<int>(std::count(alive_.begin(), alive_.end(), 1));
    if (alive < std::max(2.0, std::ceil(c_.min_member_fraction * c_.members)))
      throw common::RunError(fmt::format(
          "only {} of {} members remain ({}; ensemble.min_member_fraction = {}); member logs "
          "under {}/members/",
          alive, c_.members, stage, c_.min_member_fraction, dir_));
    return out;
  }

  Mat observed(int steps) const {
    common::H5Reader r(ck_ + "/truth.h5");
    return unflat_rows(r.read_double("/observed"), c_.report_steps + c_.forecast_steps, c_.keys())
        .topRows(steps);
  }

  void iteration(int i) {
    const int P = c_.parameters(), K = c_.report_steps, nk = c_.keys(), W = K * nk;
    const double alpha = c_.alphas[i];
    const auto outs = forward(K, i, fmt::format("esmda-{}", i + 1));
    const Mat obs = observed(K);
    Vec d_obs(W), r(W);
    const Vec s = sd();
    for (int k = 0; k < K; ++k) {
      d_obs.segment(k * nk, nk) = obs.row(k).transpose();
      r.segment(k * nk, nk) = s.array().square();
    }
    Rng pe({static_cast<std::uint64_t>(c_.seed), static_cast<std::uint64_t>(Stream::kPerturbation),
            static_cast<std::uint64_t>(i)});
    const Mat D_all = perturb_observations(d_obs, r, c_.members, alpha, pe);
    std::vector<int> cols;
    for (int j = 0; j < c_.members; ++j)
      if (alive_[j]) cols.push_back(j);
    const int Na = static_cast<int>(cols.size());
    Mat X(P + W, Na), D(W, Na);
    for (int a = 0; a < Na; ++a) {
      const int j = cols[a];
      X.col(a).head(P) = m_.col(j);
      for (int k = 0; k < K; ++k) X.col(a).segment(P + k * nk, nk) = outs[j].row(k).transpose();
      D.col(a) = D_all.col(j);
    }
    const Mat Xf = X;
    AnalysisOptions opt = c_.analysis;
    opt.alpha = alpha;
    const AnalysisReport rep = enkf_analysis(X, D, r, opt);
    Mat prior = Mat::Constant(P, c_.members, NAN), post = prior;
    Mat pred = Mat::Constant(W, c_.members, NAN);
    for (int a = 0; a < Na; ++a) {
      prior.col(cols[a]) = Xf.col(a).head(P);
      post.col(cols[a]) = X.col(a).head(P);
      pred.col(cols[a]) = Xf.col(a).tail(W);
      m_.col(cols[a]) = X.col(a).head(P);
    }
    const Vec pm = Xf.bottomRows(W).rowwise().mean();
    const double misfit = std::sqrt(((pm - d_obs).array().square() / r.array()).mean());
    common::H5Writer w(ck_ + fmt::format("/iterations/{}.h5.tmp", i));
    w.attribute("/", "alpha", alpha);
    w.attribute("/", "misfit_sd", misfit);
    w.attribute("/", "solve", rep.solve);
    w.attribute("/", "rank", static_cast<std::int64_t>(rep.rank));
    w.write("/observed", flat(d_obs));
    w.write("/prior", flat(prior), P);
    w.write("/posterior", flat(post), P);
    w.write("/predicted", flat(pred), W);
    w.close();
    fs::rename(ck_ + fmt::format("/iterations/{}.h5.tmp", i),
               ck_ + fmt::format("/iterations/{}.h5", i));
    spdlog::info(
        "ES-MDA {}/{} (alpha {:.3g}): {} members, predicted mean misfit {:.3g} sd, {} "
        "rank {}",
        i + 1, c_.alphas.size(), alpha, Na, misfit, rep.solve, rep.rank);
  }

  // Sequential EnKF cycle i: report steps i L + 1 .. (i + 1) L, members from their updated
  // states (the first cycle from the deck's equilibration); [m; s; d] updated with the
  // cycle's data, alpha = 1.
  void cycle(int i) {
    const int P = c_.parameters(), L = c_.cycle_steps, k0 = i * L, nk = c_.keys(), W = L * nk;
    std::vector<flow::opm::CellState> ends;
    const auto outs = forward(L, i, fmt::format("enkf-{}", i + 1), k0, &ends);
    const Mat obs = observed(k0 + L).bottomRows(L);
    Vec d_obs(W), r(W);
    const Vec s = sd();
    for (int k = 0; k < L; ++k) {
      d_obs.segment(k * nk, nk) = obs.row(k).transpose();
      r.segment(k * nk, nk) = s.array().square();
    }
    Rng pe({static_cast<std::uint64_t>(c_.seed), static_cast<std::uint64_t>(Stream::kPerturbation),
            static_cast<std::uint64_t>(i)});
    const Mat D_all = perturb_observations(d_obs, r, c_.members, 1.0, pe);
    std::vector<int> cols;
    for (int j = 0; j < c_.members; ++j)
      if (alive_[j]) cols.push_back(j);
    const int Na = static_cast<int>(cols.size());
    if (S_.size() == 0) {  // the layout: the arrays the first member's restart file holds
      arrays_.clear();
      auto& first = ends[cols[0]];
      cells_ = static_cast<int>(first.pressure.size());
      for (int a = 0; a < 4; ++a)
        if (!state_array(first, a)->empty()) arrays_.push_back(a);
      S_ = Mat::Zero(static_cast<Eigen::Index>(arrays_.size()) * cells_, c_.members);
    }
    const Eigen::Index ns = S_.rows();
    Mat X(P + ns + W, Na), D(W, Na);
    for (int a = 0; a < Na; ++a) {
      const int j = cols[a];
      X.col(a).head(P) = m_.col(j);
      for (std::size_t q = 0; q < arrays_.size(); ++q) {
        const auto& v = *state_array(ends[j], arrays_[q]);
        if (static_cast<int>(v.size()) != cells_)
          throw common::RunError(
              fmt::format("member {}: restart array {} has {} values, {} expected", j,
                          kStateArrays[arrays_[q]], v.size(), cells_));
        X.col(a).segment(P + static_cast<Eigen::Index>(q) * cells_, cells_) =
            Eigen::Map<const Vec>(v.data(), cells_);
      }
      for (int k = 0; k < L; ++k)
        X.col(a).segment(P + ns + k * nk, nk) = outs[j].row(k).transpose();
      D.col(a) = D_all.col(j);
    }
    const Mat Xf = X;
    const AnalysisReport rep = enkf_analysis(X, D, r, c_.analysis);
    // Keep the updated state physical: inactive cells (pressure 0 in every member) stay 0;
    // saturations in [0, 1] with SWAT + SGAS <= 1; RS >= 0; pressure >= 1 (deck units).
    std::vector<char> active(static_cast<std::size_t>(cells_), 0);
    for (int a = 0; a < Na; ++a)
      for (int cell = 0; cell < cells_; ++cell)
        if (Xf(P + cell, a) != 0) active[static_cast<std::size_t>(cell)] = 1;
    long clipped = 0;
    const auto row = [&](int array, int cell) -> Eigen::Index {
      for (std::size_t q = 0; q < arrays_.size(); ++q)
        if (arrays_[q] == array) return P + static_cast<Eigen::Index>(q) * cells_ + cell;
      return -1;
    };
    for (int a = 0; a < Na; ++a)
      for (int cell = 0; cell < cells_; ++cell) {
        if (!active[static_cast<std::size_t>(cell)]) continue;
        const auto clip = [&](Eigen::Index rw, double lo, double hi) {
          if (rw < 0) return;
          const double v = std::clamp(X(rw, a), lo, hi);
          if (v != X(rw, a)) ++clipped;
          X(rw, a) = v;
        };
        clip(row(0, cell), 1.0, INFINITY);
        clip(row(1, cell), 0.0, 1.0);
        clip(row(2, cell), 0.0, 1.0);
        clip(row(3, cell), 0.0, INFINITY);
        const Eigen::Index rw = row(1, cell), rg = row(2, cell);
        if (rw >= 0 && rg >= 0 && X(rw, a) + X(rg, a) > 1) {
          const double t = X(rw, a) + X(rg, a);
          X(rw, a) /= t;
          X(rg, a) /= t;
          ++clipped;
        }
      }
    Mat prior = Mat::Constant(P, c_.members, NAN), post = prior;
    Mat pred = Mat::Constant(W, c_.members, NAN);
    for (int a = 0; a < Na; ++a) {
      prior.col(cols[a]) = Xf.col(a).head(P);
      post.col(cols[a]) = X.col(a).head(P);
      pred.col(cols[a]) = Xf.col(a).tail(W);
      m_.col(cols[a]) = X.col(a).head(P);
      S_.col(cols[a]) = X.col(a).segment(P, ns);
    }
    const Vec pm = Xf.bottomRows(W).rowwise().mean();
    const double misfit = std::sqrt(((pm - d_obs).array().square() / r.array()).mean());
    const Vec pf = Xf.middleRows(P, cells_).rowwise().mean();
    const Vec pa = X.middleRows(P, cells_).rowwise().mean();
    double dp = 0;
    for (int cell = 0; cell < cells_; ++cell) dp = std::max(dp, std::abs(pa(cell) - pf(cell)));
    common::H5Writer w(ck_ + fmt::format("/iterations/{}.h5.tmp", i));
    w.attribute("/", "alpha", 1.0);
    w.attribute("/", "misfit_sd", misfit);
    w.attribute("/", "solve", rep.solve);
    w.attribute("/", "rank", static_cast<std::int64_t>(rep.rank));
    w.attribute("/", "first_report_step", static_cast<std::int64_t>(k0 + 1));
    w.attribute("/", "clipped", static_cast<std::int64_t>(clipped));
    w.attribute("/", "max_mean_pressure_change", dp);
    w.write("/observed", flat(d_obs));
    w.write("/prior", flat(prior), P);
    w.write("/posterior", flat(post), P);
    w.write("/predicted", flat(pred), W);
    w.write("/pressure_mean_forecast", flat(pf));
    w.write("/pressure_mean_analysis", flat(pa));
    w.close();
    fs::rename(ck_ + fmt::format("/iterations/{}.h5.tmp", i),
               ck_ + fmt::format("/iterations/{}.h5", i));
    spdlog::info(
        "EnKF cycle {}/{} (report steps {}-{}): {} members, predicted mean misfit {:.3g} sd, "
        "{} rank {}, state of {} x {} cells updated (mean pressure moved up to {:.3g}, {} "
        "values clipped)",
        i + 1, c_.analyses(), k0 + 1, k0 + L, Na, misfit, rep.solve, rep.rank, arrays_.size(),
        cells_, dp, clipped);
  }

  void save_state() {
    {
      common::H5Writer w(ck_ + "/state.h5.tmp");
      w.attribute("/", "next_iteration", static_cast<std::int64_t>(next_));
      w.write("/ln_multipliers", flat(m_), c_.parameters());
      w.write("/alive", std::vector<std::int32_t>(alive_.begin(), alive_.end()));
      if (S_.size() > 0) {  // enkf: every member's updated state, arrays_ x cells_ rows
        w.attribute("/", "cells", static_cast<std::int64_t>(cells_));
        w.write("/state_arrays", std::vector<std::int32_t>(arrays_.begin(), arrays_.end()));
        w.write("/state", flat(S_), S_.rows());
      }
      w.close();
    }
    nlohmann::json f = nlohmann::json::array();
    for (const auto& x : failures_)
      f.push_back({{"member", x.member},
                   {"iteration", x.iteration},
                   {"exit_code", x.exit_code},
                   {"stage", x.stage},
                   {"log", x.log},
                   {"message", x.message}});
    common::write_json_atomic(ck_ + "/failed.json", f);
    fs::rename(ck_ + "/state.h5.tmp", ck_ + "/state.h5");
  }

  nlohmann::json finish(double seconds) {
    const int P = c_.parameters(), K = c_.report_steps, T = K + c_.forecast_steps, nk = c_.keys();
    const int I = c_.analyses();
    const int Wi = (c_.sequential() ? c_.cycle_steps : K) * nk;  // data per analysis
    common::H5Reader tr(ck_ + "/truth.h5");
    const Vec truth = unflat(tr.read_double("/ln_multipliers"), P, 1).col(0);
    const Mat clean = unflat_rows(tr.read_double("/data"), T, nk);
    const Mat obs = unflat_rows(tr.read_double("/observed"), T, nk);
    Rng rng({static_cast<std::uint64_t>(c_.seed), static_cast<std::uint64_t>(Stream::kPrior)});
    const Mat m0 = (c_.ln_sd * rng.normal_matrix(P, c_.members)).array() + c_.ln_mean;
    const Vec prior_mean = m0.rowwise().mean();
    Vec post_mean = Vec::Zero(P);
    int alive = 0;
    for (int j = 0; j < c_.members; ++j)
      if (alive_[j]) {
        post_mean += m_.col(j);
        ++alive;
      }
    post_mean /= std::max(alive, 1);
    spdlog::info("re-running the prior and posterior means over {} report steps", T);
    const Mat rr_prior =
        opm_forward(c_, prior_mean, T, fs::absolute(dir_ + "/runs/rerun-prior").string());
    const Mat rr_post =
        opm_forward(c_, post_mean, T, fs::absolute(dir_ + "/runs/rerun-posterior").string());
    const Vec s = sd();
    const double rms0 = rms_sd(rr_prior.topRows(K), obs.topRows(K), s);
    const double rms1 = rms_sd(rr_post.topRows(K), obs.topRows(K), s);
    const auto prms = [&](const Vec& m) { return std::sqrt((m - truth).squaredNorm() / P); };

    common::OutputDir out(dir_);
    common::H5Writer w(out.path("assim.h5"));
    w.attribute("/", "units", "deck units (summary); parameters are ln(permeability multiplier)");
    w.attribute("/", "scene", c_.text);
    w.attribute("/", "version", common::version());
    w.attribute("/", "seed", static_cast<std::int64_t>(c_.seed));
    w.attribute("/", "forward", "opm");
    w.attribute("/", "method", c_.method);
    std::vector<std::string> keys;
    for (const auto& d : c_.data) keys.push_back(d.key);
    w.write("/observations/data", flat_rows(obs), nk);
    w.write("/observations/sd", flat(s));
    w.attribute("/observations", "keys", fmt::format("{}", fmt::join(keys, ",")));
    w.write("/truth/ln_multipliers", flat(truth));
    w.write("/truth/data", flat_rows(clean), nk);
    w.write("/prior_mean", flat(prior_mean));
    w.write("/posterior_mean", flat(post_mean));
    w.write("/rerun_prior", flat_rows(rr_prior), nk);
    w.write("/rerun_posterior", flat_rows(rr_post), nk);
    nlohmann::json iters = nlohmann::json::array();
    for (int i = 0; i < I; ++i) {
      common::H5Reader cr(ck_ + fmt::format("/iterations/{}.h5", i));
      const std::string g = fmt::format("/cycles/{}", i);
      for (const char* d : {"/prior", "/posterior"}) w.write(g + d, cr.read_double(d), P);
      w.write(g + "/predicted", cr.read_double("/predicted"), Wi);
      w.write(g + "/observed", cr.read_double("/observed"));
      nlohmann::json it = {{"alpha", cr.read_double_attribute("/", "alpha")},
                           {"predicted_misfit_sd", cr.read_double_attribute("/", "misfit_sd")}};
      if (c_.sequential()) {
        const auto first = cr.read_int_attribute("/", "first_report_step");
        it["report_steps"] = {first, first + c_.cycle_steps - 1};
        it["clipped_state_values"] = cr.read_int_attribute("/", "clipped");
        it["max_mean_pressure_change"] = cr.read_double_attribute("/", "max_mean_pressure_change");
        w.write(g + "/pressure_mean_forecast", cr.read_double("/pressure_mean_forecast"));
        w.write(g + "/pressure_mean_analysis", cr.read_double("/pressure_mean_analysis"));
      }
      iters.push_back(it);
    }
    w.close();
    nlohmann::json s_json = common::summary_header(c_.seed, c_.text);
    s_json["forward"] = "opm";
    s_json["method"] = c_.method;
    s_json["deck"] = c_.deck;
    s_json["members"] = c_.members;
    s_json["cycles"] = K;
    s_json["forecast_cycles"] = c_.forecast_steps;
    if (c_.sequential())
      s_json["cycle_steps"] = c_.cycle_steps;
    else
      s_json["esmda_alphas"] = c_.alphas;
    s_json["iterations"] = iters;
    s_json["queue"] = c_.inline_runs ? "inline" : c_.queue.kind;
    nlohmann::json failed = nlohmann::json::array();
    std::set<std::string> seen;
    for (const auto& f : failures_)
      if (seen.insert(fmt::format("{}/{}", f.member, f.stage)).second)
        failed.push_back({{"member", f.member},
                          {"iteration", f.iteration},
                          {"stage", f.stage},
                          {"exit_code", f.exit_code},
                          {"log", f.log},
                          {"message", f.message}});
    s_json["failed_members"] = failed;
    s_json["data_rms_initial"] = rms0;
    s_json["data_rms_final"] = rms1;
    s_json["data_rms_unit"] = "measurement standard deviations, assimilated report steps";
    if (c_.forecast_steps > 0) {
      s_json["forecast_rms_initial"] =
          rms_sd(rr_prior.bottomRows(c_.forecast_steps), clean.bottomRows(c_.forecast_steps), s);
      s_json["forecast_rms_final"] =
          rms_sd(rr_post.bottomRows(c_.forecast_steps), clean.bottomRows(c_.forecast_steps), s);
    }
    s_json["parameter_rms_initial"] = prms(prior_mean);
    s_json["parameter_rms_final"] = prms(post_mean);
    s_json["truth_ln_multipliers"] = std::vector<double>(truth.data(), truth.data() + P);
    s_json["posterior_mean_ln_multipliers"] =
        std::vector<double>(post_mean.data(), post_mean.data() + P);
    s_json["hypotheses"] = nlohmann::json::array(
        {{{"name", "plain"}, {"rms", rms1}, {"consistency", nullptr}, {"members_alive", alive}}});
    s_json["best_hypothesis"] = "plain";
    s_json["seconds"] = seconds;
    common::write_json_atomic(out.path("summary.json"), s_json);
    out.commit();
    spdlog::info("done: data rms {:.3g} -> {:.3g} sd, parameter rms {:.3g} -> {:.3g}", rms0, rms1,
                 prms(prior_mean), prms(post_mean));
    return s_json;
  }

  OpmCase c_;
  std::string dir_, exe_, ck_;
  Mat m_;
  Mat S_;                    // enkf: updated states, arrays_ (kStateArrays indices) x cells_
  std::vector<int> arrays_;  // which of PRESSURE, SWAT, SGAS, RS the state holds
  int cells_ = 0;
  std::vector<int> alive_;
  std::vector<Failure> failures_;
  int next_ = 0;
  std::unique_ptr<Queue> queue_;
};

}  // namespace

nlohmann::json run_opm_case(const std::string& case_path, const std::string& out_dir,
                            const std::string& member_exe) {
  OpmCase c = load_opm_case(case_path);
  if (!c.inline_runs) (void)make_queue(c.queue);
  fs::create_directories(out_dir);
  for (const char* sub : {"/checkpoint", "/members"})
    if (fs::exists(out_dir + sub)) fs::remove_all(out_dir + sub);
  OpmDriver d(c, out_dir, member_exe);
  d.start();
  return d.run();
}

nlohmann::json resume_opm_case(const std::string& out_dir, const std::string& member_exe) {
  const std::string ck = out_dir + "/checkpoint";
  const auto meta = nlohmann::json::parse(common::read_file(ck + "/meta.json"));
  const OpmCase c =
      load_opm_case_text(common::read_file(ck + "/case.yaml"), meta["case_file"].get<std::string>(),
                         meta["case_dir"].get<std::string>());
  OpmDriver d(c, out_dir, member_exe);
  d.load();
  return d.run();
}

}  // namespace assim
