#pragma once

namespace common {
// Project version plus git commit ("0.1.0+abc123def456"), recorded in every output.
const char* version();
}  // namespace common
