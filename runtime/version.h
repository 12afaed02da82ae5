#pragma once

namespace r3dm {
// The tool version written into dataset.xml, descriptors and lock files.
const char* version();
}  // namespace r3dm
