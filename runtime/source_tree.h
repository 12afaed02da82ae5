#pragma once
// The source dataset's files as a build copies them: untouched files become hard links in the
// staging folder (copies across filesystems). Links are only ever made to regular files inside
// the source: a symbolic link is followed only where its target stays inside the source folder.
#include <cstddef>
#include <filesystem>
#include <set>
#include <string>

#include "runtime/result.h"

namespace r3dm {

struct LinkCounts {
  size_t linked = 0, copied = 0;
};

// `src` must be canonical. Every regular file below it whose relative path is not in `skip`
// appears at the same relative path below `staging` (created new: nothing existing is written).
// Refused (input errors naming the file): a symbolic link leading outside `src`, a symbolic link
// to a folder, anything that is neither a file nor a folder (FIFO, socket, device).
Status link_untouched(const std::filesystem::path& src, const std::filesystem::path& staging,
                      const std::set<std::string>& skip, LinkCounts& counts);

// One file, `from` (a regular file) to the new path `to`: a hard link, else a copy.
Status link_or_copy(const std::filesystem::path& from, const std::filesystem::path& to,
                    LinkCounts& counts);

}  // namespace r3dm
