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
