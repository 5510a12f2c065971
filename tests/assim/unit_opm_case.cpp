// OPM cases (assim/opm_case.hpp) without running flow: the shipped SPE9 case is valid, the
// PUNQ-S3 case gives a located error naming the deck key and where to get the deck when
// the user has not put a copy there, bad layer groups are input errors, and the member
// deck carries the multipliers and ends after the asked report steps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "assim/opm_case.hpp"
#include "common/error.hpp"
#include "common/fs.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kSrc = FRACPIPE_SOURCE_DIR;
}

TEST(OpmCase, ShippedSpe9CaseIsValid) {
  const assim::OpmCase c = assim::load_opm_case(kSrc + "/cases/spe9/spe9.yaml");
  EXPECT_EQ(c.nx, 24);
  EXPECT_EQ(c.ny, 25);
  EXPECT_EQ(c.nz, 15);
  EXPECT_EQ(c.parameters(), 5);
  EXPECT_EQ(c.keys(), 51);
  EXPECT_EQ(c.alphas.size(), 4u);
  EXPECT_TRUE(assim::is_opm_case_file(kSrc + "/cases/spe9/spe9.yaml"));
  EXPECT_FALSE(assim::is_opm_case_file(kSrc + "/cases/ch7/reduced.yaml"));
}

TEST(OpmCase, PunqWithoutTheUsersDeckIsALocatedErrorSayingWhatToDo) {
  const std::string punq = kSrc + "/cases/punq/punq.yaml";
  if (fs::exists(kSrc + "/cases/punq/PUNQS3/PUNQS3.DATA"))
    GTEST_SKIP() << "a PUNQ-S3 deck is present in this checkout";
  try {
    (void)assim::load_opm_case(punq);
    FAIL() << "expected an InputError";
  } catch (const common::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("punq.yaml:12: deck:"), std::string::npos) << m;
    EXPECT_NE(m.find("PUNQS3/PUNQS3.DATA"), std::string::npos) << m;
    EXPECT_NE(m.find("not shipped"), std::string::npos) << m;
  }
}

TEST(OpmCase, BadInputIsLocated) {
  const std::string text = common::read_file(kSrc + "/cases/spe9/spe9.yaml");
  const std::string dir = kSrc + "/cases/spe9";
  auto error_of = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto p = t.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    t.replace(p, from.size(), to);
    try {
      (void)assim::load_opm_case_text(t, "spe9.yaml", dir);
    } catch (const common::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("\"1:3; 4:6", "\"0:3; 4:6").find("parameters.layers"), std::string::npos);
  EXPECT_NE(error_of("\"1:3; 4:6", "\"1:4; 4:6").find("parameters.layers"), std::string::npos);
  EXPECT_NE(error_of("ln_sd: 0.5", "ln_sd: -1").find("parameters.ln_sd"), std::string::npos);
  EXPECT_NE(error_of("members: 12", "members: 1").find("ensemble.members"), std::string::npos);
  EXPECT_NE(error_of("\"0, 0, 0, 0, 0\"", "\"0, 0\"").find("truth.ln_multipliers"),
            std::string::npos);
  EXPECT_NE(error_of("\"9.333333333333334, 7, 4, 2\"", "\"2, 2, 2\"").find("update.esmda_alphas"),
            std::string::npos);
  EXPECT_NE(error_of("sd: 10}", "sd: 0}").find("data[0].sd"), std::string::npos);
}

TEST(OpmCase, MemberDeckCarriesTheMultipliersAndEndsAfterTheReportSteps) {
  const assim::OpmCase c = assim::load_opm_case(kSrc + "/cases/spe9/spe9.yaml");
  const std::string out = (fs::temp_directory_path() / "assim_unit_opm_deck" / "M.DATA").string();
  Eigen::VectorXd m(5);
  m << 0.1, -0.2, 0.3, 0, 0.5;
  assim::write_member_deck(c, m, 7, out);
  const std::string d = common::read_file(out);
  EXPECT_NE(d.find("MULTIPLY"), std::string::npos);
  // layer 15 is in the fifth group: exp(0.5)
  EXPECT_NE(d.find("'PERMZ' " + std::to_string(std::exp(0.5)).substr(0, 6)), std::string::npos);
  EXPECT_LT(d.find("MULTIPLY"), d.find("PROPS"));  // in GRID
  EXPECT_NE(d.find("TSTEP\n 10 10 10 10 10 10 10 /\nEND"), std::string::npos);
  EXPECT_NE(d.find("INCLUDE\n '/"), std::string::npos);  // absolute include paths
  fs::remove_all(fs::path(out).parent_path());
}

TEST(OpmCase, ShippedSequentialSpe9CaseIsValidAndCycleStepsMustDivideTheReportSteps) {
  const std::string path = kSrc + "/cases/spe9/enkf.yaml";
  const assim::OpmCase c = assim::load_opm_case(path);
  EXPECT_TRUE(c.sequential());
  EXPECT_EQ(c.cycle_steps, 3);
  EXPECT_EQ(c.analyses(), 2);
  EXPECT_FALSE(assim::load_opm_case(kSrc + "/cases/spe9/reduced.yaml").sequential());
  std::string text = common::read_file(path);
  text.replace(text.find("cycle_steps: 3"), 14, "cycle_steps: 4");
  try {
    (void)assim::load_opm_case_text(text, path, kSrc + "/cases/spe9");
    FAIL() << "expected an InputError";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("update.cycle_steps"), std::string::npos) << e.what();
  }
}

TEST(OpmCase, SequentialMemberDeckRestartsFromTheGivenStateWithRestartOutput) {
  const assim::OpmCase c = assim::load_opm_case(kSrc + "/cases/spe9/enkf.yaml");
  const std::string dir = (fs::temp_directory_path() / "assim_unit_opm_restart").string();
  fs::remove_all(dir);
  Eigen::VectorXd m = Eigen::VectorXd::Constant(5, 0.25);
  // the first cycle: from the deck's equilibration, unified restart output every step
  assim::write_member_deck(c, m, 0, 3, nullptr, dir + "/0/M.DATA");
  const std::string d0 = common::read_file(dir + "/0/M.DATA");
  EXPECT_NE(d0.find("\nEQUIL"), std::string::npos);
  EXPECT_NE(d0.find("\nUNIFOUT"), std::string::npos);
  EXPECT_NE(d0.find("SCHEDULE\nRPTRST\n 'BASIC=2' /\n"), std::string::npos);
  EXPECT_EQ(d0.find("'BASIC=4'"), std::string::npos);  // the deck's own RPTRST is replaced
  EXPECT_NE(d0.find("TSTEP\n 10 10 10 /\nEND"), std::string::npos);
  // the second: from a state at report step 3 (day 30), 3 more report steps
  flow::opm::CellState st;
  st.pressure.assign(9000, 3000.0);
  st.swat.assign(9000, 0.2);
  st.sgas.assign(9000, 0.0);
  st.rs.assign(9000, 1.3);
  assim::write_member_deck(c, m, 3, 3, &st, dir + "/1/M.DATA");
  const std::string d1 = common::read_file(dir + "/1/M.DATA");
  EXPECT_EQ(d1.find("\nEQUIL"), std::string::npos);
  EXPECT_EQ(d1.find("\nRSVD"), std::string::npos);
  for (const char* kw : {"\nPRESSURE\n  3000", "\nSWAT\n  0.2", "\nSGAS\n  0", "\nRS\n  1.3",
                         "\nMULTIPLY", "'BASIC=2'", "START\n 31 'JAN' 2015 /"})
    EXPECT_NE(d1.find(kw), std::string::npos) << kw;
  EXPECT_NE(d1.find("TSTEP\n 10 10 10 /\nEND"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/1/M.DATA.full"));
  // a restart needs a state; a state of the wrong size is refused
  EXPECT_THROW(assim::write_member_deck(c, m, 3, 3, nullptr, dir + "/2/M.DATA"), common::RunError);
  st.pressure.resize(10);
  EXPECT_THROW(assim::write_member_deck(c, m, 3, 3, &st, dir + "/2/M.DATA"), common::InputError);
  fs::remove_all(dir);
}
