#pragma once
// The manifest schemas, generated from the key declarations: schemas/manifest.schema.json (JSON
// Schema of the TOML form, for editor plugins) and schemas/manifest.xsd (the XML form). The
// committed files must equal this output; a test checks it, so they cannot drift.
#include <string>

namespace r3dm {

std::string manifest_json_schema();
std::string manifest_xsd();
// The "Ranges" table of docs/manifest.md: every key with declared bounds, its table and range.
std::string ranges_markdown();

}  // namespace r3dm
