// OPM Flow through the runner (issue 4): the shipped SPE1 and SPE9 decks (OPM opm-data,
// ODbL; data/opm-data/NOTICE.md) run, and the ESmry reader returns the same
// WBHP, WOPR, WGOR and FOPT series as opm-common's `summary` tool prints. The decks are
// copied into a temporary folder first (the source is read-only); the copies get the
// summary vectors the decks do not request (FOPT in both, WGOR in SPE9) added to their
// SUMMARY section, which changes no result. A bad deck gives a RunError naming the log.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "common/process.hpp"
#include "flow/opm.hpp"

namespace fs = std::filesystem;

namespace {

// `summary` prints the float32 values with 6 decimals, "%f" below 1e7 and "%e" above
// (7 significant digits); the reader widens the same floats to double, so they differ by
// the printout's rounding: 5e-7 absolute, or 5e-7 relative for the "%e" values.
constexpr double kPrintRounding = 5.1e-7;

// A copy of ../shared/data/opm-data ships in data/opm-data with its licence notice.
const fs::path kData = fs::path(FRACPIPE_SOURCE_DIR) / "data" / "opm-data";

std::string temp_dir(const std::string& tag) {
  std::string pattern = (fs::temp_directory_path() / ("fracpipe-opm-" + tag + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

// Copies a deck folder and adds `extra` right after the SUMMARY keyword of DECK.
std::string copy_deck(const std::string& folder, const std::string& deck, const std::string& extra,
                      const std::string& dir) {
  fs::copy(kData / folder, dir, fs::copy_options::recursive);
  for (const auto& e : fs::directory_iterator(dir))
    fs::permissions(e.path(), fs::perms::owner_write, fs::perm_options::add);
  const std::string path = (fs::path(dir) / deck).string();
  std::string text = common::read_file(path);
  const std::size_t at = text.find("\nSUMMARY");
  if (at == std::string::npos) throw std::runtime_error(path + ": no SUMMARY section");
  const std::size_t eol = text.find('\n', at + 1);
  text.insert(eol + 1, extra);
  std::ofstream(path) << text;
  return path;
}

// One vector as `summary [-r] CASE KEY` prints it: a blank line, a header line, then one
// value a line.
std::vector<double> summary_tool(const std::string& summary, const std::string& key, bool report,
                                 const std::string& dir) {
  const std::string out = dir + "/summary-" + key + (report ? "-r" : "") + ".txt";
  std::vector<std::string> argv{"summary"};
  if (report) argv.push_back("-r");
  argv.push_back(summary);
  argv.push_back(key);
  const int status = common::run_program(argv, out);
  if (status != 0) throw std::runtime_error("summary failed: " + common::read_file(out));
  std::istringstream in(common::read_file(out));
  std::string header;
  while (header.find_first_not_of(" \t") == std::string::npos && std::getline(in, header)) {
  }  // `summary` starts with a blank line
  if (header.find(key) == std::string::npos) throw std::runtime_error("summary printed " + header);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

void expect_same_series(const flow::opm::Summary& s, const std::string& key,
                        const std::string& dir) {
  for (bool report : {true, false}) {
    const auto printed = summary_tool(s.path(), key, report, dir);
    const auto read = report ? s.get_report(key) : s.get(key);
    ASSERT_EQ(read.size(), printed.size()) << key << (report ? " -r" : "");
    ASSERT_GT(read.size(), 1u) << key;
    double worst = 0;
    for (std::size_t i = 0; i < read.size(); ++i)
      worst = std::max(worst, std::abs(read[i] - printed[i]) / std::max(1.0, std::abs(printed[i])));
    EXPECT_LE(worst, kPrintRounding) << key << (report ? " -r" : "");
  }
}

bool have_flow() {
  const std::string log = (fs::temp_directory_path() / "fracpipe-which-flow.log").string();
  try {
    return common::run_program({"flow", "--help"}, log) == 0;
  } catch (const common::RunError&) {
    return false;
  }
}

}  // namespace

TEST(OpmFlow, Spe1MatchesSummaryTool) {
  if (!have_flow()) GTEST_SKIP() << "flow not installed (Debian's libopm-simulators-bin)";
  const std::string dir = temp_dir("spe1");
  const std::string deck = copy_deck("spe1", "SPE1CASE1.DATA", "FOPT\n", dir + "/deck");
  const flow::opm::FlowRun run = flow::opm::run_flow(deck, dir + "/out");
  std::printf("SPE1: flow took %.2f s\n", run.seconds);
  const flow::opm::Summary s(run.summary);
  for (const char* key : {"WBHP:PROD", "WOPR:PROD", "WGOR:PROD", "FOPT", "TIME"}) {
    ASSERT_TRUE(s.has(key)) << key;
    expect_same_series(s, key, dir);
  }
  EXPECT_EQ(s.unit("WBHP:PROD"), "PSIA");  // SPE1CASE1 is a FIELD-unit deck
  const auto fopt = s.get("FOPT");
  EXPECT_TRUE(std::is_sorted(fopt.begin(), fopt.end()));
  EXPECT_GT(fopt.back(), 0);
  EXPECT_THROW(s.get("WBHP:NOSUCHWELL"), common::RunError);
  fs::remove_all(dir);
}

TEST(OpmFlow, Spe9MatchesSummaryTool) {
  if (!have_flow()) GTEST_SKIP() << "flow not installed (Debian's libopm-simulators-bin)";
  const std::string dir = temp_dir("spe9");
  const std::string deck = copy_deck("spe9", "SPE9.DATA", "FOPT\nWGOR\n/\n", dir + "/deck");
  const flow::opm::FlowRun run = flow::opm::run_flow(deck, dir + "/out");
  std::printf("SPE9: flow took %.2f s\n", run.seconds);
  const flow::opm::Summary s(run.summary);
  // SPE9's injector is INJE1; PRODU2 .. PRODU26 produce. Two producers and the field.
  for (const char* key : {"WBHP:PRODU2", "WOPR:PRODU2", "WGOR:PRODU2", "WBHP:PRODU21",
                          "WOPR:PRODU21", "WBHP:INJE1", "FOPT"}) {
    ASSERT_TRUE(s.has(key)) << key;
    expect_same_series(s, key, dir);
  }
  fs::remove_all(dir);
}

TEST(OpmFlow, BadDeckIsARunErrorNamingTheLog) {
  if (!have_flow()) GTEST_SKIP() << "flow not installed (Debian's libopm-simulators-bin)";
  const std::string dir = temp_dir("bad");
  const std::string deck = dir + "/BAD.DATA";
  std::ofstream(deck) << "RUNSPEC\nDIMENS\n 1 1 /\nNOT_A_KEYWORD\n";
  try {
    flow::opm::run_flow(deck, dir + "/out");
    FAIL() << "a bad deck must fail";
  } catch (const common::RunError& e) {
    const std::string what = e.what();
    const std::string log = dir + "/out/BAD.flow.log";
    EXPECT_NE(what.find(log), std::string::npos) << what;
    EXPECT_TRUE(fs::exists(log));
  }
  EXPECT_FALSE(fs::exists(dir + "/out/BAD.SMSPEC"));
  EXPECT_THROW(flow::opm::run_flow(dir + "/NOPE.DATA", dir + "/out"), common::InputError);
  EXPECT_THROW(flow::opm::Summary(dir + "/out/NOPE"), common::RunError);
  fs::remove_all(dir);
}

// Sequential EnKF restarts OPM Flow from a state (issue 5, deliverable 4). SPE1 (two years
// of it: the first 24 monthly report steps) runs uninterrupted; a second run starts from
// the first run's state at the end of year one (PRESSURE, SWAT, SGAS, RS of report step
// 12, read from its UNRST) through write_restart_deck and runs year two. Both must agree.
//
// They cannot agree to round-off: the restarted run sees the same cell state (stored as
// float32, 6e-8 relative) but not the rest of what flow carries across a report step:
// the wells start afresh and the time step restarts from flow's initial step (1 day)
// instead of continuing the uninterrupted run's step sizes, so the two runs step through
// year two differently. The measure of that time-discretisation difference is a third
// run: the uninterrupted run again with time steps capped at 10 days. The restarted run
// must be as close to the uninterrupted run as that one is (kStepFactor times its
// difference, plus a floor for quantities that barely move), on the field oil rate, the
// producer's bottom-hole pressure, the field GOR and pressure, and the pressure and gas
// saturation of every cell at every report step of year two. A factor and not equality:
// two different step sequences have errors of the same order, not the same size (measured
// on 2026-12-13: restarted/capped = 0.35 (WBHP), 0.54 (FGOR), 0.13 (FPR), 1.7 (cell
// pressure), 1.6 (cell SGAS, at the gas front next to the producer); docs/assim-queue.md).
// For scale: OPM's own RESTART/SKIPREST of the same deck at the same step differs from the
// base by 20 % (WBHP) and 39 % (FGOR), measured by hand, more than this restart does.
namespace {

constexpr double kStepFactor = 2.0;  // restart vs base within 2x (cap-10-days vs base)
constexpr double kRelFloor = 2e-3;   // 0.2 %: below this the series agree anyway
constexpr int kRestartStep = 12;     // end of year one (12 monthly report steps)

std::string spe1_two_years(const std::string& dir) {
  const std::string deck = copy_deck("spe1", "SPE1CASE1.DATA", "FOPT\nFPR\n", dir);
  std::string text = common::read_file(deck);
  const auto at = text.find("\nTSTEP");
  const auto end = text.find('/', at);
  if (at == std::string::npos || end == std::string::npos)
    throw std::runtime_error(deck + ": no TSTEP");
  text.replace(at, end - at + 1,
               "\nTSTEP\n31 28 31 30 31 30 31 31 30 31 30 31\n"
               "31 28 31 30 31 30 31 31 30 31 30 31 /");
  // RPTSOL RESTART=2: the initial (equilibrated) state goes into the UNRST as step 0
  const auto sol = text.find("\nSOLUTION");
  if (sol == std::string::npos) throw std::runtime_error(deck + ": no SOLUTION");
  text.insert(text.find('\n', sol + 1) + 1, "RPTSOL\n 'RESTART=2' /\n");
  std::ofstream(deck) << text;
  return deck;
}

// Largest relative difference of `key` between `run` (shifted by `offset` days) and
// `ref` at the report times they share after the restart.
double series_difference(const flow::opm::Summary& ref, const flow::opm::Summary& run,
                         const std::string& key, double offset) {
  const auto tr = ref.get_report("TIME"), vr = ref.get_report(key);
  const auto tx = run.get_report("TIME"), vx = run.get_report(key);
  double worst = 0;
  int matched = 0;
  for (std::size_t i = 0; i < tx.size(); ++i)
    for (std::size_t j = 0; j < tr.size(); ++j)
      if (std::abs(tx[i] + offset - tr[j]) < 1e-3 && tr[j] > offset + 1e-3) {
        worst = std::max(worst, std::abs(vx[i] - vr[j]) / std::max(std::abs(vr[j]), 1e-12));
        ++matched;
      }
  EXPECT_GE(matched, 12) << key << ": report times do not line up";
  return worst;
}

double field_difference(const std::vector<double>& a, const std::vector<double>& b, double scale) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst / scale;
}

}  // namespace

TEST(OpmFlow, Spe1RestartFromReportStepStateContinuesTheRun) {
  if (!have_flow()) GTEST_SKIP() << "flow not installed (Debian's libopm-simulators-bin)";
  const std::string dir = temp_dir("restart");
  const std::string deck = spe1_two_years(dir + "/deck");
  const auto base = flow::opm::run_flow(deck, dir + "/base");
  const auto capped =
      flow::opm::run_flow(deck, dir + "/capped", {"--solver-max-time-step-in-days=10"});

  const auto state = flow::opm::read_restart_state(base.summary, kRestartStep);
  EXPECT_NEAR(state.time_days, 365.0, 1e-9);
  ASSERT_EQ(state.pressure.size(), 300u);
  ASSERT_EQ(state.rs.size(), 300u);  // SPE1 has DISGAS
  const std::string restart_deck = dir + "/restart-deck/SPE1R.DATA";
  flow::opm::write_restart_deck(deck, restart_deck, state);
  const std::string text = common::read_file(restart_deck);
  EXPECT_EQ(text.find("\nEQUIL"), std::string::npos);
  EXPECT_NE(text.find("\nPRESSURE"), std::string::npos);
  EXPECT_NE(text.find("1 'JAN' 2016"), std::string::npos);  // START moved one year on
  const auto restarted = flow::opm::run_flow(restart_deck, dir + "/restarted");
  std::printf("SPE1 two years: base %.1f s, capped %.1f s, restarted (year two) %.1f s\n",
              base.seconds, capped.seconds, restarted.seconds);

  const flow::opm::Summary sb(base.summary), sc(capped.summary), sr(restarted.summary);
  for (const char* key : {"FOPR", "WBHP:PROD", "FGOR", "FPR"}) {
    const double d_restart = series_difference(sb, sr, key, state.time_days);
    const double d_steps = series_difference(sb, sc, key, state.time_days);
    std::printf(
        "%-10s year two, max relative difference to the base run: restarted %.2e, "
        "10-day steps %.2e\n",
        key, d_restart, d_steps);
    EXPECT_LE(d_restart, std::max(kRelFloor, kStepFactor * d_steps)) << key;
  }
  // cell states at every report step of year two
  double dp_restart = 0, dp_steps = 0, dsg_restart = 0, dsg_steps = 0;
  for (int step = 1; step <= 24 - kRestartStep; ++step) {
    const auto b = flow::opm::read_restart_state(base.summary, kRestartStep + step);
    const auto c = flow::opm::read_restart_state(capped.summary, kRestartStep + step);
    const auto r = flow::opm::read_restart_state(restarted.summary, step);
    EXPECT_NEAR(r.time_days + state.time_days, b.time_days, 1e-6);
    const double p_scale = *std::max_element(b.pressure.begin(), b.pressure.end());
    dp_restart = std::max(dp_restart, field_difference(r.pressure, b.pressure, p_scale));
    dp_steps = std::max(dp_steps, field_difference(c.pressure, b.pressure, p_scale));
    dsg_restart = std::max(dsg_restart, field_difference(r.sgas, b.sgas, 1.0));
    dsg_steps = std::max(dsg_steps, field_difference(c.sgas, b.sgas, 1.0));
  }
  std::printf(
      "year two, max cell difference over its 12 report steps: pressure (relative to "
      "the largest) restarted %.2e, 10-day steps %.2e; SGAS restarted %.2e, 10-day "
      "steps %.2e\n",
      dp_restart, dp_steps, dsg_restart, dsg_steps);
  EXPECT_LE(dp_restart, std::max(kRelFloor, kStepFactor * dp_steps));
  EXPECT_LE(dsg_restart, std::max(kRelFloor, kStepFactor * dsg_steps));
  fs::remove_all(dir);
}

// The deck writer on its own: a restart from report step 0 (the equilibrated initial
// state, written as explicit arrays) follows the same time steps as the original run, so
// the two agree to what the float32 restart arrays and the solver's convergence
// tolerances allow (kZeroStepRel; measured 2026-12-13: 2.4e-5 WBHP, 1.8e-5 FGOR, 9e-6 FPR).
constexpr double kZeroStepRel = 1e-4;

TEST(OpmFlow, Spe1RestartFromStepZeroReproducesTheRun) {
  if (!have_flow()) GTEST_SKIP() << "flow not installed (Debian's libopm-simulators-bin)";
  const std::string dir = temp_dir("restart0");
  const std::string deck = spe1_two_years(dir + "/deck");
  const auto base = flow::opm::run_flow(deck, dir + "/base");
  const auto state = flow::opm::read_restart_state(base.summary, 0);
  EXPECT_EQ(state.time_days, 0.0);
  flow::opm::write_restart_deck(deck, dir + "/r/SPE1R0.DATA", state);
  const auto again = flow::opm::run_flow(dir + "/r/SPE1R0.DATA", dir + "/again");
  const flow::opm::Summary sb(base.summary), sa(again.summary);
  for (const char* key : {"WBHP:PROD", "FGOR", "FPR"}) {
    const auto tb = sb.get_report("TIME"), ta = sa.get_report("TIME");
    const auto vb = sb.get_report(key), va = sa.get_report(key);
    ASSERT_EQ(ta.size(), tb.size()) << key;
    double worst = 0;
    for (std::size_t i = 0; i < vb.size(); ++i) {
      EXPECT_NEAR(ta[i], tb[i], 1e-6);
      worst = std::max(worst, std::abs(va[i] - vb[i]) / std::max(std::abs(vb[i]), 1e-12));
    }
    std::printf("%-10s restart from step 0 vs original, max relative difference %.2e\n", key,
                worst);
    EXPECT_LE(worst, kZeroStepRel) << key;
  }
  fs::remove_all(dir);
}

// SPE9 (INCLUDE files, three TSTEP blocks with well changes between them): a restart deck
// written into another folder is accepted by flow (dry run: parsed and set up, not run).
TEST(OpmFlow, Spe9RestartDeckIsAcceptedByFlow) {
  if (!have_flow()) GTEST_SKIP() << "flow not installed (Debian's libopm-simulators-bin)";
  const std::string dir = temp_dir("restart-spe9");
  const std::string deck = copy_deck("spe9", "SPE9.DATA", "", dir + "/deck");
  flow::opm::CellState state;
  const std::size_t cells = 24 * 25 * 15;
  state.pressure.assign(cells, 3600.0);
  state.swat.assign(cells, 0.2);
  state.sgas.assign(cells, 0.0);
  state.rs.assign(cells, 1.39);
  state.report_step = 2;
  const std::string out = dir + "/elsewhere/SPE9R.DATA";
  flow::opm::write_restart_deck(deck, out, state);
  const std::string text = common::read_file(out);
  EXPECT_EQ(text.find("\nEQUIL"), std::string::npos);
  EXPECT_NE(text.find("INCLUDE\n '" + dir + "/deck/"), std::string::npos);
  const std::string log = dir + "/dry-run.log";
  const int status = common::run_program(
      {"flow", out, "--output-dir=" + dir + "/out", "--enable-dry-run=true"}, log);
  EXPECT_EQ(status, 0) << common::read_file(log);
  fs::remove_all(dir);
}

TEST(OpmFlow, RestartDeckChecksTheState) {
  const std::string dir = temp_dir("restart-bad");
  const std::string deck = spe1_two_years(dir + "/deck");
  flow::opm::CellState state;
  state.pressure.assign(299, 4000.0);  // SPE1 has 300 cells
  state.swat.assign(300, 0.12);
  state.sgas.assign(300, 0.0);
  state.rs.assign(300, 1.27);
  state.report_step = 1;
  EXPECT_THROW(flow::opm::write_restart_deck(deck, dir + "/r.DATA", state), common::InputError);
  state.pressure.assign(300, 4000.0);
  state.report_step = 25;  // the two-year deck has 24
  EXPECT_THROW(flow::opm::write_restart_deck(deck, dir + "/r.DATA", state), common::InputError);
  state.report_step = 2;
  flow::opm::write_restart_deck(deck, dir + "/r.DATA", state);
  EXPECT_NE(common::read_file(dir + "/r.DATA").find("1 'MAR' 2015"), std::string::npos);
  EXPECT_THROW(flow::opm::read_restart_state(dir + "/NOPE", 1), common::RunError);
  fs::remove_all(dir);
}
