#include "flow/opm.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opm/io/eclipse/ESmry.hpp>
#include <sstream>

#include "common/error.hpp"
#include "common/process.hpp"

namespace fs = std::filesystem;

namespace flow::opm {

FlowRun run_flow(const std::string& deck, const std::string& output_dir,
                 const std::vector<std::string>& extra_args, const std::string& executable) {
  if (!fs::is_regular_file(deck))
    throw common::InputError({deck, 0}, "deck", "Eclipse deck not found");
  std::error_code ec;
  fs::create_directories(output_dir, ec);
  if (ec) throw common::RunError("cannot create " + output_dir + ": " + ec.message());
  const std::string name = fs::path(deck).stem().string();
  FlowRun run;
  run.log = (fs::path(output_dir) / (name + ".flow.log")).string();
  run.summary = (fs::path(output_dir) / name).string();
  std::vector<std::string> argv{executable, deck, "--output-dir=" + output_dir};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = common::run_program(argv, run.log);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != 0)
    throw common::RunError("OPM Flow failed on " + deck + " (exit status " +
                           std::to_string(status) + "); see its log " + run.log);
  if (!fs::exists(run.summary + ".SMSPEC"))
    throw common::RunError("OPM Flow wrote no " + run.summary + ".SMSPEC for " + deck +
                           "; see its log " + run.log);
  return run;
}

struct Summary::Impl {
  std::string path;
  std::unique_ptr<Opm::EclIO::ESmry> smry;
};

Summary::Summary(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  std::string spec = path;
  if (fs::path(spec).extension() != ".SMSPEC") spec += ".SMSPEC";
  if (!fs::exists(spec)) throw common::RunError("summary file " + spec + " not found");
  try {
    impl_->smry = std::make_unique<Opm::EclIO::ESmry>(spec);
    impl_->smry->loadData();
  } catch (const std::exception& e) {
    throw common::RunError("cannot read summary " + spec + ": " + e.what());
  }
}

Summary::~Summary() = default;
Summary::Summary(Summary&&) noexcept = default;
Summary& Summary::operator=(Summary&&) noexcept = default;

bool Summary::has(const std::string& key) const {
  return impl_->smry->hasKey(key);
}

std::vector<std::string> Summary::keys() const {
  return impl_->smry->keywordList();
}

namespace {
void require(const Opm::EclIO::ESmry& s, const std::string& path, const std::string& key) {
  if (s.hasKey(key)) return;
  const std::string mnemonic = key.substr(0, key.find(':'));
  std::string similar;
  for (const auto& k : s.keywordList(mnemonic + "*")) similar += (similar.empty() ? "" : ", ") + k;
  throw common::RunError("summary " + path + " has no vector " + key +
                         (similar.empty() ? "" : " (it has " + similar + ")"));
}
std::vector<double> widen(const std::vector<float>& v) {
  return {v.begin(), v.end()};
}
}  // namespace

std::vector<double> Summary::get(const std::string& key) const {
  require(*impl_->smry, impl_->path, key);
  return widen(impl_->smry->get(key));
}

std::vector<double> Summary::get_report(const std::string& key) const {
  require(*impl_->smry, impl_->path, key);
  return widen(impl_->smry->get_at_rstep(key));
}

std::string Summary::unit(const std::string& key) const {
  require(*impl_->smry, impl_->path, key);
  return impl_->smry->get_unit(key);
}

const std::string& Summary::path() const {
  return impl_->path;
}

}  // namespace flow::opm

// ---------------------------------------------------------------------------------------
// Restart from a cell state.

#include <opm/io/eclipse/EGrid.hpp>
#include <opm/io/eclipse/ERst.hpp>

namespace flow::opm {
namespace {

// Days from 1970-01-01 of a civil date (H. Hinnant's days_from_civil), and back.
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

void civil_from_days(long z, long& y, unsigned& m, unsigned& d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  y = static_cast<long>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp + (mp < 10 ? 3 : -9);
  y += m <= 2;
}

const char* kMonths[12] = {"JAN", "FEB", "MAR", "APR", "MAY", "JUN",
                           "JUL", "AUG", "SEP", "OCT", "NOV", "DEC"};

// One keyword of a deck: its line (with line number) and the raw lines up to the next.
struct Keyword {
  std::string name;
  int line = 0;
  std::vector<std::string> text;  // the keyword line first, then its data lines
};

std::string strip_comment(const std::string& line) {
  const auto p = line.find("--");
  return p == std::string::npos ? line : line.substr(0, p);
}

bool is_keyword_line(const std::string& line, std::string& name) {
  if (line.empty() || !(line[0] >= 'A' && line[0] <= 'Z')) return false;
  std::size_t e = 0;
  while (e < line.size() && (std::isupper(static_cast<unsigned char>(line[e])) ||
                             std::isdigit(static_cast<unsigned char>(line[e])) || line[e] == '_' ||
                             line[e] == '-' || line[e] == '+'))
    ++e;
  if (e > 8) return false;
  const std::string rest = strip_comment(line.substr(e));
  if (rest.find_first_not_of(" \t\r") != std::string::npos) return false;
  name = line.substr(0, e);
  return true;
}

std::vector<Keyword> split_deck(const std::string& text) {
  std::vector<Keyword> out;
  out.push_back({"", 0, {}});  // whatever precedes the first keyword
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    std::string name;
    if (is_keyword_line(line, name)) out.push_back({name, n, {}});
    out.back().text.push_back(line);
  }
  return out;
}

// Data tokens of a keyword (comments removed, quotes kept, "/" its own token).
std::vector<std::string> tokens(const Keyword& k) {
  std::vector<std::string> out;
  for (std::size_t i = 1; i < k.text.size(); ++i) {
    const std::string line = strip_comment(k.text[i]);
    std::size_t p = 0;
    while (p < line.size()) {
      if (std::isspace(static_cast<unsigned char>(line[p]))) {
        ++p;
      } else if (line[p] == '/') {
        out.push_back("/");
        ++p;
      } else if (line[p] == '\'') {
        const auto q = line.find('\'', p + 1);
        const auto e = q == std::string::npos ? line.size() : q + 1;
        out.push_back(line.substr(p, e - p));
        p = e;
      } else {
        std::size_t e = p;
        while (e < line.size() && !std::isspace(static_cast<unsigned char>(line[e])) &&
               line[e] != '/')
          ++e;
        out.push_back(line.substr(p, e - p));
        p = e;
      }
    }
  }
  return out;
}

std::string unquote(const std::string& s) {
  return s.size() >= 2 && s.front() == '\'' && s.back() == '\'' ? s.substr(1, s.size() - 2) : s;
}

// A date record "DAY 'MON' YEAR" as days since 1970.
long parse_date(const std::vector<std::string>& t, std::size_t at, const std::string& deck,
                const Keyword& k) {
  if (at + 2 >= t.size())
    throw common::InputError({deck, k.line}, k.name, "expected DAY 'MONTH' YEAR");
  std::string mon = unquote(t[at + 1]);
  for (auto& c : mon) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (mon == "JLY") mon = "JUL";
  int m = 0;
  for (int i = 0; i < 12; ++i)
    if (mon == kMonths[i]) m = i + 1;
  if (m == 0) throw common::InputError({deck, k.line}, k.name, "unknown month '" + mon + "'");
  try {
    return days_from_civil(std::stol(t[at + 2]), static_cast<unsigned>(m),
                           static_cast<unsigned>(std::stoi(t[at])));
  } catch (const std::logic_error&) {
    throw common::InputError({deck, k.line}, k.name, "expected DAY 'MONTH' YEAR");
  }
}

std::string date_text(long days) {
  long y = 0;
  unsigned m = 0, d = 0;
  civil_from_days(days, y, m, d);
  return " " + std::to_string(d) + " '" + kMonths[m - 1] + "' " + std::to_string(y) + " /";
}

void append_array(std::string& out, const std::string& name, const std::vector<double>& v) {
  out += name + "\n";
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.9g", v[i]);
    out += (i % 6 == 0 ? "  " : " ") + std::string(buf);
    if (i % 6 == 5 || i + 1 == v.size()) out += "\n";
  }
  out += "/\n";
}

}  // namespace

CellState read_restart_state(const std::string& case_path, int report_step) {
  const std::string unrst = case_path + ".UNRST", egrid = case_path + ".EGRID";
  for (const auto& f : {unrst, egrid})
    if (!fs::exists(f))
      throw common::RunError(f +
                             " not found (the deck needs UNIFOUT and RPTRST 'BASIC=...' "
                             "for unified restart output)");
  CellState state;
  state.report_step = report_step;
  try {
    Opm::EclIO::EGrid grid(egrid);
    Opm::EclIO::ERst rst(unrst);
    if (!rst.hasReportStepNumber(report_step))
      throw common::RunError(unrst + " has no report step " + std::to_string(report_step));
    rst.loadReportStepNumber(report_step);
    const auto dims = grid.dimension();
    const std::size_t total = static_cast<std::size_t>(grid.totalNumberOfCells());
    std::vector<int> global_of_active(static_cast<std::size_t>(grid.activeCells()), -1);
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i) {
          const int a = grid.active_index(i, j, k);
          if (a >= 0) global_of_active[static_cast<std::size_t>(a)] = grid.global_index(i, j, k);
        }
    const auto load = [&](const std::string& name, std::vector<double>& to, bool required) {
      if (!rst.hasArray(name, report_step)) {
        if (required)
          throw common::RunError(unrst + " report step " + std::to_string(report_step) +
                                 " has no " + name);
        return;
      }
      const auto& v = rst.getRestartData<float>(name, report_step);
      if (v.size() != global_of_active.size())
        throw common::RunError(unrst + ": " + name + " has " + std::to_string(v.size()) +
                               " values for " + std::to_string(global_of_active.size()) +
                               " active cells");
      to.assign(total, 0.0);
      for (std::size_t a = 0; a < v.size(); ++a)
        to[static_cast<std::size_t>(global_of_active[a])] = v[a];
    };
    load("PRESSURE", state.pressure, true);
    load("SWAT", state.swat, false);
    load("SGAS", state.sgas, false);
    load("RS", state.rs, false);
    if (rst.hasArray("DOUBHEAD", report_step))
      state.time_days = rst.getRestartData<double>("DOUBHEAD", report_step).at(0);
  } catch (const common::RunError&) {
    throw;
  } catch (const std::exception& e) {
    throw common::RunError("cannot read restart state from " + unrst + ": " + e.what());
  }
  return state;
}

void write_restart_deck(const std::string& deck, const std::string& out_deck,
                        const CellState& state) {
  if (!fs::is_regular_file(deck))
    throw common::InputError({deck, 0}, "deck", "Eclipse deck not found");
  std::ifstream in(deck);
  std::stringstream buf;
  buf << in.rdbuf();
  auto kws = split_deck(buf.str());
  const fs::path deck_dir = fs::absolute(deck).parent_path();

  // RUNSPEC facts
  bool water = false, gas = false, disgas = false;
  long nx = 0, ny = 0, nz = 0;
  std::string section;
  for (const auto& k : kws) {
    if (k.name == "RUNSPEC" || k.name == "GRID" || k.name == "EDIT" || k.name == "PROPS" ||
        k.name == "REGIONS" || k.name == "SOLUTION" || k.name == "SUMMARY" || k.name == "SCHEDULE")
      section = k.name;
    if (k.name == "ACTIONX" || k.name == "UDQ" || k.name == "VAPOIL")
      throw common::InputError({deck, k.line}, k.name,
                               "not supported when restarting from a cell state");
    if (section != "RUNSPEC") continue;
    if (k.name == "WATER") water = true;
    if (k.name == "GAS") gas = true;
    if (k.name == "DISGAS") disgas = true;
    if (k.name == "DIMENS") {
      const auto t = tokens(k);
      if (t.size() < 3) throw common::InputError({deck, k.line}, "DIMENS", "expected NX NY NZ");
      nx = std::stol(t[0]);
      ny = std::stol(t[1]);
      nz = std::stol(t[2]);
    }
  }
  const auto cells = static_cast<std::size_t>(nx * ny * nz);
  const auto check = [&](const std::vector<double>& v, const char* name, bool needed) {
    if (!needed) return;
    if (v.size() != cells)
      throw common::InputError({deck, 0}, name,
                               "the state has " + std::to_string(v.size()) + " values; DIMENS " +
                                   std::to_string(nx) + " x " + std::to_string(ny) + " x " +
                                   std::to_string(nz) + " needs " + std::to_string(cells));
  };
  check(state.pressure, "PRESSURE", true);
  check(state.swat, "SWAT", water);
  check(state.sgas, "SGAS", gas);
  check(state.rs, "RS", disgas);
  if (state.report_step < 0) throw common::InputError({deck, 0}, "report_step", "must be >= 0");

  // The dropped report steps, and the restart date.
  long start_day = 0;
  bool have_start = false;
  double dropped_days = 0;
  int to_drop = state.report_step;
  long date = 0;
  std::string out;
  section.clear();
  bool solution_written = false;
  for (auto& k : kws) {
    if (k.name == "RUNSPEC" || k.name == "GRID" || k.name == "EDIT" || k.name == "PROPS" ||
        k.name == "REGIONS" || k.name == "SOLUTION" || k.name == "SUMMARY" ||
        k.name == "SCHEDULE") {
      if (section == "SOLUTION" && !solution_written) {
        append_array(out, "PRESSURE", state.pressure);
        if (water) append_array(out, "SWAT", state.swat);
        if (gas) append_array(out, "SGAS", state.sgas);
        if (disgas) append_array(out, "RS", state.rs);
        solution_written = true;
      }
      section = k.name;
      if (section == "SCHEDULE" && have_start) date = start_day;
    }
    std::vector<std::string> text = k.text;
    if (k.name == "START") {
      start_day = parse_date(tokens(k), 0, deck, k);
      have_start = true;
      continue;  // written once the restart date is known
    }
    if (k.name == "INCLUDE") {
      const auto t = tokens(k);
      if (t.empty()) throw common::InputError({deck, k.line}, "INCLUDE", "no file name");
      fs::path p = unquote(t[0]);
      if (p.is_relative()) p = deck_dir / p;
      text = {"INCLUDE", " '" + p.string() + "' /"};
    }
    if (section == "SOLUTION" && (k.name == "EQUIL" || k.name == "RSVD" || k.name == "RVVD" ||
                                  k.name == "PBVD" || k.name == "PDVD" || k.name == "PRESSURE" ||
                                  k.name == "SWAT" || k.name == "SGAS" || k.name == "RS"))
      continue;
    if (section == "SCHEDULE" && to_drop > 0 && k.name == "TSTEP") {
      std::vector<double> steps;
      for (const auto& t : tokens(k)) {
        if (t == "/") break;
        const auto star = t.find('*');
        try {
          if (star == std::string::npos) {
            steps.push_back(std::stod(t));
          } else {
            const int n = std::stoi(t.substr(0, star));
            for (int r = 0; r < n; ++r) steps.push_back(std::stod(t.substr(star + 1)));
          }
        } catch (const std::logic_error&) {
          throw common::InputError({deck, k.line}, "TSTEP", "not a number: " + t);
        }
      }
      std::size_t used = 0;
      while (used < steps.size() && to_drop > 0) {
        dropped_days += steps[used++];
        --to_drop;
      }
      if (used == steps.size()) continue;
      text = {"TSTEP"};
      std::string line;
      for (std::size_t i = used; i < steps.size(); ++i) {
        char b[32];
        std::snprintf(b, sizeof b, " %.10g", steps[i]);
        line += b;
      }
      text.push_back(line + " /");
    } else if (section == "SCHEDULE" && to_drop > 0 && k.name == "DATES") {
      const auto t = tokens(k);
      std::vector<std::vector<std::string>> records(1);
      for (const auto& s : t) {
        if (s == "/") {
          if (records.back().empty()) break;  // the empty record ends DATES
          records.emplace_back();
        } else {
          records.back().push_back(s);
        }
      }
      if (records.back().empty()) records.pop_back();
      std::size_t used = 0;
      while (used < records.size() && to_drop > 0) {
        date = parse_date(records[used++], 0, deck, k);
        --to_drop;
      }
      dropped_days = static_cast<double>(date - start_day);
      if (used == records.size()) continue;
      text = {"DATES"};
      for (std::size_t i = used; i < records.size(); ++i) {
        std::string line;
        for (const auto& s : records[i]) line += " " + s;
        text.push_back(line + " /");
      }
      text.push_back("/");
    }
    for (const auto& line : text) out += line + "\n";
  }
  if (!have_start) throw common::InputError({deck, 0}, "START", "the deck has no START date");
  if (!solution_written)
    throw common::InputError({deck, 0}, "SOLUTION", "the deck has no SOLUTION section");
  if (to_drop > 0)
    throw common::InputError(
        {deck, 0}, "SCHEDULE",
        "has fewer than " + std::to_string(state.report_step) + " report steps");
  if (std::abs(dropped_days - std::round(dropped_days)) > 1e-9)
    throw common::InputError({deck, 0}, "TSTEP",
                             "the restart falls inside a day; only whole days are supported");
  if (state.time_days > 0 && std::abs(state.time_days - dropped_days) > 1e-6 * (1 + dropped_days))
    throw common::InputError({deck, 0}, "SCHEDULE",
                             "report step " + std::to_string(state.report_step) + " is at day " +
                                 std::to_string(dropped_days) + " but the state is at day " +
                                 std::to_string(state.time_days));
  // START goes right after RUNSPEC's keyword list: put it where the old one was.
  const std::string start_text =
      "START\n" + date_text(start_day + static_cast<long>(std::llround(dropped_days))) + "\n";
  const auto runspec = out.find("RUNSPEC");
  const auto eol = out.find('\n', runspec == std::string::npos ? 0 : runspec);
  out.insert(eol == std::string::npos ? out.size() : eol + 1, start_text);
  std::error_code ec;
  if (fs::path(out_deck).has_parent_path())
    fs::create_directories(fs::path(out_deck).parent_path(), ec);
  std::ofstream f(out_deck, std::ios::trunc);
  f << out;
  if (!f) throw common::RunError("cannot write " + out_deck);
}

namespace {
std::string read_deck(const std::string& deck) {
  if (!fs::is_regular_file(deck))
    throw common::InputError({deck, 0}, "deck", "Eclipse deck not found");
  std::ifstream in(deck);
  std::stringstream buf;
  buf << in.rdbuf();
  if (!in) throw common::RunError("cannot read " + deck);
  return buf.str();
}
bool is_section(const std::string& n) {
  return n == "RUNSPEC" || n == "GRID" || n == "EDIT" || n == "PROPS" || n == "REGIONS" ||
         n == "SOLUTION" || n == "SUMMARY" || n == "SCHEDULE";
}
}  // namespace

std::vector<int> deck_dimensions(const std::string& deck) {
  for (const auto& k : split_deck(read_deck(deck)))
    if (k.name == "DIMENS") {
      const auto t = tokens(k);
      try {
        if (t.size() >= 3) return {std::stoi(t[0]), std::stoi(t[1]), std::stoi(t[2])};
      } catch (const std::logic_error&) {
      }
      throw common::InputError({deck, k.line}, "DIMENS", "expected NX NY NZ /");
    }
  throw common::InputError({deck, 0}, "DIMENS", "the deck has no DIMENS");
}

void write_edited_deck(const std::string& deck, const std::string& out_deck, const DeckEdit& edit) {
  const auto kws = split_deck(read_deck(deck));
  const fs::path deck_dir = fs::absolute(deck).parent_path();
  std::string out, section;
  bool grid_seen = false, ended = false;
  int steps = 0;  // report steps written so far
  for (const auto& k : kws) {
    if (is_section(k.name)) {
      if (section == "GRID" && !edit.grid_append.empty()) out += edit.grid_append + "\n";
      section = k.name;
      if (section == "GRID") grid_seen = true;
    }
    if (k.name == "END") break;
    std::vector<std::string> text = k.text;
    if (k.name == "INCLUDE") {
      const auto t = tokens(k);
      if (t.empty()) throw common::InputError({deck, k.line}, "INCLUDE", "no file name");
      fs::path p = unquote(t[0]);
      if (p.is_relative()) p = deck_dir / p;
      text = {"INCLUDE", " '" + p.string() + "' /"};
    }
    if (section == "SCHEDULE" && edit.report_steps > 0 && k.name == "TSTEP") {
      std::vector<std::string> kept;
      for (const auto& t : tokens(k)) {
        if (t == "/") break;
        const auto star = t.find('*');
        try {
          const int n = star == std::string::npos ? 1 : std::stoi(t.substr(0, star));
          const std::string v = star == std::string::npos ? t : t.substr(star + 1);
          (void)std::stod(v);
          for (int r = 0; r < n && steps < edit.report_steps; ++r, ++steps) kept.push_back(v);
        } catch (const std::logic_error&) {
          throw common::InputError({deck, k.line}, "TSTEP", "not a number: " + t);
        }
      }
      std::string line;
      for (const auto& v : kept) line += " " + v;
      text = {"TSTEP", line + " /"};
      ended = steps >= edit.report_steps;
    } else if (section == "SCHEDULE" && edit.report_steps > 0 && k.name == "DATES") {
      std::vector<std::vector<std::string>> records(1);
      for (const auto& s : tokens(k)) {
        if (s == "/") {
          if (records.back().empty()) break;
          records.emplace_back();
        } else {
          records.back().push_back(s);
        }
      }
      if (records.back().empty()) records.pop_back();
      text = {"DATES"};
      for (std::size_t i = 0; i < records.size() && steps < edit.report_steps; ++i, ++steps) {
        std::string line;
        for (const auto& s : records[i]) line += " " + s;
        text.push_back(line + " /");
      }
      text.push_back("/");
      ended = steps >= edit.report_steps;
    }
    for (const auto& line : text) out += line + "\n";
    if (ended) break;
  }
  if (!grid_seen) throw common::InputError({deck, 0}, "GRID", "the deck has no GRID section");
  if (edit.report_steps > 0 && steps < edit.report_steps)
    throw common::InputError({deck, 0}, "SCHEDULE",
                             "has " + std::to_string(steps) + " report steps, " +
                                 std::to_string(edit.report_steps) + " were asked for");
  out += "END\n";
  std::error_code ec;
  if (fs::path(out_deck).has_parent_path())
    fs::create_directories(fs::path(out_deck).parent_path(), ec);
  {
    std::ofstream f(out_deck + ".tmp", std::ios::trunc);
    f << out;
    if (!f) throw common::RunError("cannot write " + out_deck);
  }
  fs::rename(out_deck + ".tmp", out_deck);
}

}  // namespace flow::opm
