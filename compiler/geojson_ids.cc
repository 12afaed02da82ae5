#include "compiler/geojson_ids.h"

#include "runtime/json_read.h"

namespace r3dm {

namespace {

std::optional<std::string> id_text(const JsonValue& v) {
  if (v.type == JsonValue::Type::kString || v.type == JsonValue::Type::kNumber) return v.text;
  return std::nullopt;
}

std::optional<std::string> feature_id_of(const JsonValue& f) {
  if (auto it = f.members.find("id"); it != f.members.end()) return id_text(it->second);
  return id_text(f["properties"]["id"]);
}

}  // namespace

std::optional<std::vector<std::optional<std::string>>> geojson_feature_ids(std::string_view text) {
  auto doc = parse_json(text);
  if (!doc.ok() || !doc->is_object()) return std::nullopt;
  std::vector<std::optional<std::string>> out;
  const std::string& type = (*doc)["type"].str();
  if (type == "Feature") {
    out.push_back(feature_id_of(*doc));
  } else if (type == "FeatureCollection") {
    for (const JsonValue& f : (*doc)["features"].items) out.push_back(feature_id_of(f));
  } else {
    return std::nullopt;
  }
  return out;
}

}  // namespace r3dm
