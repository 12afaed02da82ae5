#pragma once
// How loud the command is: -q (errors only), default, -v (detail, OSG's own notices), and
// whether progress is drawn as a bar (--progress, or a terminal on stderr).
#include <string>

#include "compiler/diagnostics.h"

namespace r3dm::cli {

struct Output {
  int verbosity = 1;            // 0 = -q, 1 = default, 2 = -v
  bool force_progress = false;  // --progress
};

// The process-wide settings, filled by parse() from the common flags.
Output& output();
inline bool quiet() { return output().verbosity == 0; }
inline bool verbose() { return output().verbosity >= 2; }

// printf to stdout unless -q: summaries and "ok" lines, never a command's requested output.
void say(const char* format, ...) __attribute__((format(printf, 1, 2)));
// printf to stderr with -v only.
void detail(const char* format, ...) __attribute__((format(printf, 1, 2)));

// The diagnostics to print: all of them, or with -q the errors only (with their notes).
std::string rendered(const Diagnostics& d);

// Routes OSG's notices (osg::notify) through detail(): shown with -v as "osg: ...", hidden
// otherwise. Call once at start-up; OSG_NOTIFY_LEVEL still sets what OSG emits at all.
void route_osg_notices();

}  // namespace r3dm::cli
