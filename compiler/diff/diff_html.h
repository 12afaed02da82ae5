#pragma once
// The html format of `r3dm-edit diff`: one self-contained page (no external file: pictures are
// embedded as data: URIs, style and script inline) with the total, the summary table and, per
// added or changed edit, its keys, effects and a before/after slider over its pictures.
#include <map>
#include <string>

#include "compiler/diff/diff_report.h"

namespace r3dm {

// The PNG bytes of one edit's pictures ("" = none).
struct EditImages {
  std::string before, after, dz;
};

std::string diff_html(const ManifestDiff& d, const ReportOptions& o,
                      const std::map<std::string, EditImages>& images);

// RFC 4648 base64.
std::string base64(const std::string& bytes);

}  // namespace r3dm
