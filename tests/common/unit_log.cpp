#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/fs.hpp"
#include "common/log.hpp"
#include "test_util.hpp"

TEST(Logging, PatternAndFileSink) {
  const std::string file = common_test::scratch_dir() + "/run.log";
  testing::internal::CaptureStderr();
  common::setup_logging("fracsim", false, file);
  spdlog::info("hello {}", 42);
  spdlog::debug("not shown");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "[fracsim] info: hello 42\n");
  spdlog::default_logger()->flush();
  const std::string log = common::read_file(file);
  EXPECT_NE(log.find("[fracsim] info: hello 42"), std::string::npos) << log;
  common::setup_logging("fracsim", false);
}

TEST(Logging, QuietKeepsWarningsAndSilencesProgress) {
  testing::internal::CaptureStderr();
  common::setup_logging("fracsim", true);
  EXPECT_TRUE(common::logging_quiet());
  spdlog::info("chatter");
  spdlog::warn("careful");
  {
    common::Progress p("step", 10);
    for (int i = 1; i <= 10; ++i) p.update(i, "t = 1 s");
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "[fracsim] warning: careful\n");
  common::setup_logging("fracsim", false);
  EXPECT_FALSE(common::logging_quiet());
}

TEST(Logging, ProgressPrintsNothingForShortWork) {
  common::setup_logging("fracsim", false);
  testing::internal::CaptureStderr();
  {
    common::Progress p("step", 1000);
    for (int i = 1; i <= 1000; ++i) p.update(i);
    p.finish();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(PhaseTimer, AccumulatesInFirstUseOrder) {
  common::PhaseTimer t;
  t.add("mechanics", 1.5);
  t.add("genesis", 0.5);
  t.add("mechanics", 2.0);
  {
    auto s = t.scope("output");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(t.get("mechanics"), 3.5);
  EXPECT_EQ(t.get("never"), 0.0);
  EXPECT_GE(t.get("output"), 0.015);
  ASSERT_EQ(t.all().size(), 3u);
  EXPECT_EQ(t.all()[0].first, "mechanics");
  EXPECT_EQ(t.all()[1].first, "genesis");
  EXPECT_EQ(t.all()[2].first, "output");
}
