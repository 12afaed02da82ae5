#pragma once
// `r3dm-edit explain OUT [FILE|TILE...]`: why the build at OUT rebuilt or kept each file, read
// from OUT/r3dm-edit.explain.json (written by the build, runtime/exec/explain.h).
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/result.h"

namespace r3dm {

struct JsonValue;
class JsonWriter;

// One file's entry of r3dm-edit.explain.json written again as read (explain --json, merge).
void explain_entry_json(JsonWriter& j, const std::string& path, const JsonValue& f);

// Text (one line per file, its reasons indented below) or JSON (the file's own form, filtered).
// `select`: file paths relative to OUT or tile names (map_L_X_Y); empty = every file. A
// selector that names nothing in the build is an input error listing a few that exist.
Result<std::string> explain_report(const std::filesystem::path& out,
                                   const std::vector<std::string>& select, bool json);

}  // namespace r3dm
