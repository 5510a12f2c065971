// docs/assim.md carries the key reference generated from the declared keys (`assim keys`);
// it must not drift from them. The shipped chapter 7 cases must stay valid.
#include <gtest/gtest.h>

#include "assim/case.hpp"
#include "assim/opm_case.hpp"
#include "common/fs.hpp"

TEST(AssimDocs, KeyReferenceMatchesDeclaredKeys) {
  const std::string doc = common::read_file(FRACPIPE_SOURCE_DIR "/docs/assim.md");
  const std::string ref = assim::assim_schema().reference_markdown("assim keys");
  EXPECT_NE(doc.find(ref), std::string::npos)
      << "regenerate the key section of docs/assim.md with: build/assim/assim keys";
  const std::string opm = assim::opm_schema().reference_markdown("assim keys, forward: opm");
  EXPECT_NE(doc.find(opm), std::string::npos)
      << "regenerate the key section of docs/assim.md with: build/assim/assim keys";
}

TEST(AssimDocs, ShippedCasesAreValid) {
  for (const char* f :
       {"/cases/ch7/accurate.yaml", "/cases/ch7/hypotheses.yaml", "/cases/ch7/reduced.yaml",
        "/cases/ch7/openfoam.yaml", "/cases/ch7/esmda.yaml"}) {
    assim::Case c;
    EXPECT_NO_THROW(c = assim::load_case(std::string(FRACPIPE_SOURCE_DIR) + f)) << f;
    EXPECT_EQ(c.cells(), 400);
    EXPECT_EQ(c.data(), 6);
  }
}
