#pragma once
// flatten: set the terrain inside a footprint to one height (docs/edits/flatten.md).
#include "compiler/edits/edit_kind.h"
