#include "compiler/diff/diff_html.h"

#include <cstdint>

namespace r3dm {

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) v |= uint32_t(uint8_t(in[i + 1])) << 8;
    if (i + 2 < in.size()) v |= uint32_t(uint8_t(in[i + 2]));
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[v & 63] : '=';
  }
  return out;
}

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// Width and height from a PNG's IHDR (bytes 16..23), so the slider's layers line up.
std::pair<int, int> png_size(const std::string& png) {
  if (png.size() < 24 || png.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be = [&](size_t at) {
    return int(uint32_t(uint8_t(png[at])) << 24 | uint32_t(uint8_t(png[at + 1])) << 16 |
               uint32_t(uint8_t(png[at + 2])) << 8 | uint32_t(uint8_t(png[at + 3])));
  };
  return {be(16), be(20)};
}

const char* kStyle = R"(<style>
body { font: 14px/1.4 sans-serif; margin: 2em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; }
code { background: #f4f4f4; }
.added { color: #1a7f37; } .removed { color: #cf222e; } .changed { color: #9a6700; }
.slider { position: relative; display: inline-block; vertical-align: top; }
.slider img { display: block; }
.slider .before { position: absolute; top: 0; left: 0; overflow: hidden; width: 50%; height: 100%;
  border-right: 2px solid #fff; }
.slider input { display: block; width: 100%; margin: 4px 0 0 0; }
.dz { display: inline-block; vertical-align: top; margin-left: 1em; }
</style>
)";

std::string slider(const std::string& id, const EditImages& im) {
  const auto [w, h] = png_size(im.after);
  const std::string size =
      " width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) + "\"";
  std::string s = "<div class=\"slider\" id=\"slider-" + esc(id) + "\">\n";
  s += "<img class=\"after-image\" alt=\"after\"" + size + " src=\"data:image/png;base64," +
       base64(im.after) + "\">\n";
  s += "<div class=\"before\"><img class=\"before-image\" alt=\"before\"" + size +
       " src=\"data:image/png;base64," + base64(im.before) + "\"></div>\n";
  s += "<input type=\"range\" min=\"0\" max=\"100\" value=\"50\" aria-label=\"before / after\" "
       "oninput=\"this.parentNode.querySelector('.before').style.width = this.value + '%'\">\n";
  s += "</div>\n";
  if (!im.dz.empty())
    s += "<div class=\"dz\"><img alt=\"dz\" src=\"data:image/png;base64," + base64(im.dz) +
         "\"><br>dz (after - before)</div>\n";
  return s;
}

void keys_table(std::string& s, const EditDiff& e) {
  if (e.changes.empty()) return;
  s += "<table><tr><th>key</th><th>old</th><th>new</th></tr>\n";
  for (const KeyChange& c : e.changes)
    s += "<tr><td>" + esc(c.key) + "</td><td><code>" + esc(c.old_value) + "</code></td><td><code>" +
         esc(c.new_value) + "</code></td></tr>\n";
  s += "</table>\n";
}

}  // namespace

std::string diff_html(const ManifestDiff& d, const ReportOptions& o,
                      const std::map<std::string, EditImages>& images) {
  std::string s =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>r3dm-edit "
      "diff " +
      esc(d.old_label) + " &#8594; " + esc(d.new_label) + "</title>\n" + kStyle +
      "</head>\n<body>\n";
  s += "<h1>r3dm-edit diff <code>" + esc(d.old_label) + "</code> &#8594; <code>" +
       esc(d.new_label) + "</code></h1>\n<p><strong>" + esc(diff_total(d)) + "</strong></p>\n";
  s += "<table><tr><th></th><th>edit</th><th>kind</th><th>status</th></tr>\n";
  for (const EditDiff& e : d.edits)
    if (e.status != EditStatus::kUnchanged)
      s += std::string("<tr class=\"") + status_name(e.status) + "\"><td>" +
           (e.status == EditStatus::kAdded     ? "+"
            : e.status == EditStatus::kRemoved ? "-"
                                               : "~") +
           "</td><td><a href=\"#edit-" + esc(e.id) + "\">" + esc(e.id) + "</a></td><td>" +
           esc(e.kind) + "</td><td>" + status_name(e.status) + "</td></tr>\n";
  s += "</table>\n";
  for (const EditDiff& e : d.edits) {
    if (e.status == EditStatus::kUnchanged || e.status == EditStatus::kReordered) continue;
    s += "<h2 id=\"edit-" + esc(e.id) + "\" class=\"" + status_name(e.status) + "\">" + esc(e.id) +
         " (" + esc(e.kind) + ", " + status_name(e.status) + ")</h2>\n";
    keys_table(s, e);
    s += "<ul>\n";
    for (const FootprintChange& f : e.footprints)
      s += "<li>" + esc(f.key) + ": " + esc(footprint_text(f)) + "</li>\n";
    if (o.effects)
      if (auto it = o.effects->find(e.id); it != o.effects->end())
        s += "<li>ground: " + esc(ground_text(it->second.ground)) + "</li>\n";
    s += "</ul>\n";
    if (auto it = images.find(e.id); it != images.end() && !it->second.after.empty())
      s += slider(e.id, it->second);
  }
  // The page states how many of its pictures decoded: what a headless check can read back.
  s += "<script>window.addEventListener('load', function () {\n"
       "  var n = 0; document.querySelectorAll('img').forEach(function (i) { if (i.naturalWidth > "
       "0) n++; });\n"
       "  document.body.setAttribute('data-pictures-loaded', String(n));\n});</script>\n";
  return s + "</body>\n</html>\n";
}

}  // namespace r3dm
