// The human-readable plan (what `r3dm-edit plan` prints): per edit its kind's lines
// (runtime/ops/<kind>.cc write_text), its box and tiles per level; then the files to rewrite.
#include <sstream>

#include "compiler/resolve.h"
#include "runtime/ops/op_util.h"

namespace r3dm {

namespace {

void edit_text(std::ostream& o, const Plan& p, const PlanEdit& e, size_t& total_tiles) {
  using ops::f2;
  o << "\n" << e.kind() << " '" << e.id << "'  (" << e.source << ")\n";
  std::visit([&](const auto& op) { ops::write_text(o, e, op, p.info); }, e.op);
  o << "  bbox      x " << f2(e.bbox[0]) << " .. " << f2(e.bbox[2]) << ", y " << f2(e.bbox[1])
    << " .. " << f2(e.bbox[3]) << "\n";
  for (size_t i = e.tiles_per_level.size(); i-- > 0;) {
    const auto& ts = e.tiles_per_level[i];
    if (ts.empty()) continue;
    total_tiles += ts.size();
    o << "  level " << (p.info.root_level + int(i)) << "  " << ts.size() << " tile(s): ";
    for (size_t k = 0; k < ts.size() && k < 4; ++k) o << (k ? ", " : "") << ts[k].name();
    if (ts.size() > 4) o << ", ... (" << ts.size() - 4 << " more)";
    o << "\n";
  }
}

}  // namespace

std::string plan_text(const Plan& p) {
  std::ostringstream o;
  o << "plan for " << p.manifest << " on " << p.dataset << "\n";
  size_t total_tiles = 0;
  for (const PlanEdit& e : p.edits) edit_text(o, p, e, total_tiles);
  o << "\nfiles to rewrite (" << p.files.size() << "):\n";
  for (const PlanFile& f : p.files) {
    o << "  " << f.path << ":";
    for (size_t k = 0; k < f.tiles.size() && k < 5; ++k) o << " " << f.tiles[k].node;
    if (f.tiles.size() > 5) o << " ... (" << f.tiles.size() - 5 << " more)";
    o << "\n";
  }
  o << "\ntotal: " << p.edits.size() << " edit(s), " << total_tiles << " tile(s), "
    << p.files.size() << " file(s); plan " << p.hash.substr(0, 12) << "\n";
  return o.str();
}

}  // namespace r3dm
