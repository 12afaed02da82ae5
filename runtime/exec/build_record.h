#pragma once
// What a build records of each output file in OUT/r3dm-edit.lock, and what the next build reads
// back: the file's inputs (input_hash.h), the SHA-256 of what was written, and the exact bounds
// a parent file takes from it (so that a kept file feeds its rebuilt parent the same doubles a
// clean build would).
#include <filesystem>
#include <map>
#include <string>

#include "runtime/dataset.h"
#include "runtime/exec/input_hash.h"
#include "runtime/json.h"
#include "runtime/json_read.h"

namespace r3dm::exec {

struct FileRecord {
  FileInputs inputs;
  std::string out, descriptor_out;  // SHA-256 of the file and descriptor written
  double zlo = 0, zhi = 0;          // world z range of the file's subtree
  // World x, y extent of the subtree (FileResult::xy); empty (min > max) in a lock file written
  // before it was recorded, which then counts as the file's square.
  std::array<double, 4> xy{1e300, 1e300, -1e300, -1e300};
  std::map<TileKey, Box3> boxes;  // local bounds of each of its transforms
};

struct PreviousBuild {
  bool present = false;
  std::string absent_because;                // when not present: why (for explain)
  std::map<std::string, FileRecord> files;   // by path
  std::map<std::string, std::string> edits;  // edit id -> content text (plan_edit_text)
};

// The "files" and "edits" members of a lock file's JSON (written by lock_file_json).
void write_records(JsonWriter& j, const std::map<std::string, FileRecord>& files,
                   const std::map<std::string, std::string>& edits);

// SHA-256 of what write_records writes for these records: the lock file's "records_sha256".
std::string records_sha256(const std::map<std::string, FileRecord>& files,
                           const std::map<std::string, std::string>& edits);

// One file's record as write_records wrote it.
FileRecord read_record(const JsonValue& f);

// The previous build at `out`, from its lock file. Never an error: a missing, unreadable or
// foreign lock file, or one whose records no longer match their checksum (edited or damaged
// since), means there is no previous build to reuse (absent_because says why).
PreviousBuild read_previous_build(const std::filesystem::path& out);

}  // namespace r3dm::exec
