#pragma once
// The keys of the manifest's top level and of its defaults table (the edits' keys are declared
// by their kinds, compiler/edits/). Readers, validation, fmt and the schemas all use these.
#include "compiler/keys.h"

namespace r3dm {

const TableDecl& manifest_decl();
const TableDecl& defaults_decl();

}  // namespace r3dm
