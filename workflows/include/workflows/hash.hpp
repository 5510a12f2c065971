#pragma once
// Content hashes that decide whether a stage is up to date (docs/workflows.md, "Skipping").
#include <string>

namespace workflows {

// sha256 of a file's bytes, or of a folder: the sorted list of its entries, each
// "d REL" for a folder and "f REL SHA256" for a file, recursively (so names, structure and
// contents count, times do not). Entries named .partial-* (a run in progress) are left out.
// Symbolic links are followed. Throws common::RunError when `path` does not exist or
// cannot be read.
std::string content_hash(const std::string& path);

}  // namespace workflows
