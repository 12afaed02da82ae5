#pragma once
// patch: a sculpted extract split back onto its tiles and propagated (docs/edits/patch.md).
#include "compiler/edits/edit_kind.h"
