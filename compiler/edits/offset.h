#pragma once
// offset: raise or lower the terrain inside a footprint by dz (docs/edits/offset.md).
#include "compiler/edits/edit_kind.h"
