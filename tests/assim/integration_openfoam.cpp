// [integration] The chapter 7 case (seed 7.4.1) with its members on OpenFOAM for real
// (cases/ch7/openfoam.yaml: 12 members, 8 daily updates + 4 days of forecast, the true
// fracture hypothesis, local queue of width 2): every member runs fracpipeDarcyFoam in its
// own folder and, from the second cycle on, continues that case after the driver wrote
// its updated p and K into the latest time folder. The same case text with
// `forward: builtin` and members inline is the reference.
//
// Tolerance: both models discretise the same equation with the same transmissibilities
// and Peaceman indices; they differ by the linear solvers (CHOLMOD, direct; OpenFOAM PCG
// to a 1e-10 normalised residual) and by OpenFOAM's ASCII fields (17 digits). Measured on
// this case: truth data 1.2e-6 measurement sd apart, posterior mean ln k 2.5e-7 apart after
// 10 updates (2026-12-13). Asserted: data 1e-4 sd, ln k 1e-4, rms and consistency 1e-4
// relative: 100x the measured differences, and still four orders of magnitude below the
// measurement error, so the filter cannot tell the two forward models apart.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <regex>

#include "assim/driver.hpp"
#include "common/fs.hpp"
#include "common/h5.hpp"
#include "flow/openfoam.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kExe = std::string(FRACPIPE_BINARY_DIR) + "/assim/assim";
const std::string kCase = std::string(FRACPIPE_SOURCE_DIR) + "/cases/ch7/openfoam.yaml";

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
}  // namespace

TEST(AssimOpenFoam, Ch7EnsembleThroughOpenFoamMatchesTheBuiltinModel) {
  if (flow::openfoam::solver_path().empty())
    GTEST_SKIP() << "fracpipeDarcyFoam not built: run flow/openfoam/fetch_headers.sh and "
                    "reconfigure";
  const fs::path tmp = fs::temp_directory_path() / "assim_integration_openfoam";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const std::string of_out = (tmp / "openfoam").string(), bi_out = (tmp / "builtin").string();

  const std::string text = common::read_file(kCase);
  ASSERT_NE(text.find("forward: openfoam"), std::string::npos);
  std::string bi_text =
      std::regex_replace(text, std::regex("forward: openfoam"), "forward: builtin");
  bi_text = std::regex_replace(bi_text, std::regex("kind: local"), "kind: inline");
  const std::string bi_case = (tmp / "builtin.yaml").string();
  common::write_file_atomic(bi_case, bi_text);

  const auto t0 = std::chrono::steady_clock::now();
  const auto of = assim::run_case(kCase, of_out, kExe);
  const double of_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto bi = assim::run_case(bi_case, bi_out, "");
  std::cout << "OpenFOAM members: " << of_seconds << " s wall\n";

  EXPECT_EQ(of["forward"], "openfoam");
  EXPECT_EQ(bi["forward"], "builtin");
  EXPECT_TRUE(of["failed_members"].empty()) << of["failed_members"].dump();
  const int K = of["cycles"], F = of["forecast_cycles"];

  // Every member continued its own case: one solver launch per cycle on the same folder
  // (log.fracpipeDarcyFoam, .1, ... .K for K cycles and the forecast), time folders up to
  // the end of the forecast.
  for (int j = 0; j < of["members"].get<int>(); ++j) {
    const fs::path md = fs::path(of_out) / "members" / "h1_true" / std::to_string(j) / "openfoam";
    EXPECT_TRUE(fs::exists(md / ("log.fracpipeDarcyFoam." + std::to_string(K)))) << md;
    EXPECT_FALSE(fs::exists(md / ("log.fracpipeDarcyFoam." + std::to_string(K + 1)))) << md;
    EXPECT_TRUE(fs::exists(md / std::to_string((K + F) * 86400))) << md;
  }

  // Same numbers as the built-in model, to the tolerance above.
  common::H5Reader a(of_out + "/assim.h5"), b(bi_out + "/assim.h5");
  const auto sd = a.read_double("/observations/sd");
  const auto ta = a.read_double("/truth/data"), tb = b.read_double("/truth/data");
  ASSERT_EQ(ta.size(), tb.size());
  double data_diff = 0;
  for (std::size_t i = 0; i < ta.size(); ++i)
    data_diff = std::max(data_diff, std::abs(ta[i] - tb[i]) / sd[i % sd.size()]);
  const double lnk_diff = max_abs_diff(a.read_double("/hypotheses/h1_true/posterior_mean"),
                                       b.read_double("/hypotheses/h1_true/posterior_mean"));
  const auto& ha = of["hypotheses"][0];
  const auto& hb = bi["hypotheses"][0];
  const double rms_rel = std::abs(ha["rms"].get<double>() / hb["rms"].get<double>() - 1);
  const double cons_rel =
      std::abs(ha["consistency"].get<double>() / hb["consistency"].get<double>() - 1);
  std::cout << "OpenFOAM vs builtin: truth data " << data_diff << " sd, posterior mean ln k "
            << lnk_diff << ", re-run rms " << rms_rel << " and consistency " << cons_rel
            << " relative\n"
            << "OpenFOAM: data rms " << of["data_rms_initial"] << " -> " << ha["rms"]
            << ", open-fracture ln k error " << ha["open_fracture_error_initial"] << " -> "
            << ha["open_fracture_error_final"] << ", parameter rms " << of["parameter_rms_initial"]
            << " -> " << ha["parameter_rms_final"] << "\n";
  EXPECT_LT(data_diff, 1e-4);
  EXPECT_LT(lnk_diff, 1e-4);
  EXPECT_LT(rms_rel, 1e-4);
  EXPECT_LT(cons_rel, 1e-4);

  // And the filter does its job on OpenFOAM (the validation criteria of the built-in case).
  EXPECT_LE(ha["open_fracture_error_final"].get<double>(),
            0.5 * ha["open_fracture_error_initial"].get<double>());
  EXPECT_LT(ha["rms"].get<double>(), of["data_rms_initial"].get<double>());
  fs::remove_all(tmp);
}
