#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "common/summary.hpp"
#include "common/version.hpp"
#include "test_util.hpp"

using common::sha256_hex;

// Vectors from FIPS 180-4 / NIST CSRC examples; the padding-boundary lengths (55, 56, 63,
// 64, 65, 119, 120 bytes) were checked against Python's hashlib.
TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(sha256_hex("The quick brown fox jumps over the lazy dog"),
            "d7a8fbb307d7809469ca9abcb0082e4f8d5651e46d3cdb762d02d0bf37c9e592");
}

TEST(Sha256, PaddingBoundaries) {
  const std::pair<std::size_t, const char*> cases[] = {
      {55, "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318"},
      {56, "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a"},
      {63, "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34"},
      {64, "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb"},
      {65, "635361c48bb9eab14198e76ea8ab7f1a41685d6ad62aa9146d301d4f17eb0ae0"},
      {119, "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb"},
      {120, "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c"}};
  for (const auto& [n, hex] : cases) EXPECT_EQ(sha256_hex(std::string(n, 'a')), hex) << n;
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);  // high bytes, embedded NUL
  EXPECT_EQ(sha256_hex(bytes), "40aff2e9d2d8922e47afd4648e6967497158785fbd1da870e7110266bf944880");
}

TEST(Summary, Header) {
  const nlohmann::json j = common::summary_header(42, "abc");
  EXPECT_EQ(j["version"], common::version());
  EXPECT_EQ(j["seed"], 42);
  EXPECT_EQ(j["scene_sha256"], "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Summary, WriteJsonAtomic) {
  const std::string dir = common_test::scratch_dir();
  const std::string path = dir + "/summary.json";
  nlohmann::json j = common::summary_header(7, "scene");
  j["result"] = {{"length", 12.5}};
  common::write_json_atomic(path, j);
  const std::string text = common::read_file(path);
  EXPECT_EQ(nlohmann::json::parse(text), j);
  EXPECT_NE(text.find("\n  \"result\": {\n    \"length\": 12.5\n  },"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  j["seed"] = 8;  // replaces
  common::write_json_atomic(path, j);
  EXPECT_EQ(nlohmann::json::parse(common::read_file(path))["seed"], 8);
  EXPECT_THROW(common::write_json_atomic(dir + "/no/such/dir/s.json", j), common::RunError);
}
