// docs/scene-reference.md is generated from the declared keys (`fracsim keys`); it must not
// drift from them.
#include <gtest/gtest.h>

#include "common/fs.hpp"
#include "fracsim/scene.hpp"

TEST(Docs, SceneReferenceMatchesDeclaredKeys) {
  const std::string doc = common::read_file(FRACPIPE_SOURCE_DIR "/docs/scene-reference.md");
  EXPECT_EQ(doc, fracsim::scene_schema().reference_markdown("fracsim scene keys"))
      << "regenerate with: build/fracsim/fracsim keys > docs/scene-reference.md";
}

TEST(Docs, ShippedScenesAreValid) {
  for (const char* f : {"/cases/quickstart.yaml", "/cases/pressurised_crack.yaml",
                        "/cases/verification/sneddon.yaml"})
    EXPECT_NO_THROW(fracsim::load_scene(std::string(FRACPIPE_SOURCE_DIR) + f)) << f;
}
