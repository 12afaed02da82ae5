#pragma once
// How long-running runtime steps report progress without knowing about terminals.
#include <cstddef>
#include <functional>
#include <string>

namespace r3dm {

// Called with (stage, done, total); may be called from any thread, never concurrently.
using ProgressFn = std::function<void(const std::string& stage, size_t done, size_t total)>;

}  // namespace r3dm
