#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace common {

// summary.json helpers. Every summary carries version, seed and the scene's sha256.
nlohmann::json summary_header(long seed, const std::string& scene_text);
// Writes JSON (pretty, 2 spaces) to `path` through a temporary name + rename.
void write_json_atomic(const std::string& path, const nlohmann::json& j);

// SHA-256 of a byte string as lowercase hex (FIPS 180-4; used for provenance and caches).
std::string sha256_hex(const std::string& data);

}  // namespace common
