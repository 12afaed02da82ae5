#pragma once
// The CLI's exit statuses, the only place they are defined.
namespace r3dm::exit_code {
inline constexpr int kOk = 0;
inline constexpr int kFailed = 1;   // the input has errors, or a check found problems
inline constexpr int kUsage = 2;    // bad command line
inline constexpr int kRuntime = 3;  // I/O or environment failure while doing the work
}  // namespace r3dm::exit_code
