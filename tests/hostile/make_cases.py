#!/usr/bin/env python3
"""Writes the hostile corpus (issue 11) into cases/ and outside/, and the case list cases.txt.

Run from anywhere; review `git diff` afterwards. Goldens come from the test itself:
R3DM_UPDATE_GOLDEN=1 build/tests/r3dm_tests --gtest_filter='Hostile*'.
Each case is `COMMAND MANIFEST [--FLAG...] [ENV=VALUE...]`, run in cases/ (the manifest folder);
outside/ sits beside it, so anything that reaches it has escaped.
"""
import json
import os
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "cases")
OUTSIDE = os.path.join(HERE, "outside")
HEAD = 'schema_version = 1\ncrs = "EPSG:3006+5613"\n'
POLY = "[[536900.0, 6475100.0], [536950.0, 6475100.0], [536950.0, 6475150.0], [536900.0, 6475150.0]]"
LAT, LON = 58.4154, 15.6326  # inside the small test dataset (EPSG:3006)
lines = []


def write(rel, text, mode="w"):
    p = os.path.join(CASES, rel)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    with open(p, mode) as f:
        f.write(text)


def case(command, rel, text=None, env=""):
    # Manifests sit at the top of cases/ (their inputs are relative to it): "num/x" -> "num_x".
    for group in ("num/", "id/", "xml/", "toml/", "fp/"):
        if rel.startswith(group):
            rel = rel.replace("/", "_", 1)
    if text is not None:
        write(rel, text)
    lines.append(f"{command} {rel}{' ' + env if env else ''}")


def link(rel, target):
    p = os.path.join(CASES, rel)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    os.symlink(target, p)


def offset(extra="", dz="1.0", footprint=f"polygon = {POLY}", eid='"e"'):
    return f'{HEAD}\n[[edit]]\nid = {eid}\nkind = "offset"\ndz = {dz}\n{extra}\n[edit.footprint]\n{footprint}\n'


def flatten(height="5.0", extra="", footprint=f"polygon = {POLY}"):
    return f'{HEAD}\n[[edit]]\nid = "f"\nkind = "flatten"\nheight = {height}\n{extra}\n[edit.footprint]\n{footprint}\n'


def model(source="models/ok.obj", position='[536925.0, 6475125.0, "terrain"]', extra="", tables=""):
    return (f'{HEAD}\n[[edit]]\nid = "m"\nkind = "model"\nsource = "{source}"\nposition = {position}\n{extra}\n'
            f"{tables}")


def patch(source, extra=""):
    return f'{HEAD}\n[[edit]]\nid = "p"\nkind = "patch"\nsource = "{source}"\n{extra}\n'


def geo(name, obj):
    write(f"geo/{name}", obj if isinstance(obj, str) else json.dumps(obj))


def fc(rings, fid="f1", props=None, crs=None, geom="Polygon"):
    f = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "id": fid, "properties": props or {}, "geometry": {"type": geom, "coordinates": rings}}]}
    if crs:
        f["crs"] = {"type": "name", "properties": {"name": crs}}
    return f


def square(d=0.0003, lon=LON, lat=LAT):
    return [[[lon - d, lat - d], [lon + d, lat - d], [lon + d, lat + d], [lon - d, lat + d], [lon - d, lat - d]]]


def main():
    for d in (CASES, OUTSIDE):
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
    # ---- outside/: what no case may reach
    with open(os.path.join(OUTSIDE, "a.geojson"), "w") as f:
        json.dump(fc(square()), f)
    with open(os.path.join(OUTSIDE, "x.mtl"), "w") as f:
        f.write("newmtl a\nmap_Kd tex.png\n")
    with open(os.path.join(OUTSIDE, "tex.png"), "w") as f:
        f.write("not really a png\n")
    with open(os.path.join(OUTSIDE, "p.csv"), "w") as f:
        f.write("WKT,id\n\"POLYGON((0 0,1 0,1 1,0 0))\",1\n")
    with open(os.path.join(OUTSIDE, "m.obj"), "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")

    # ---- the manifest file itself
    link("zero.toml", "/dev/zero")
    link("null.toml", "/dev/null")
    link("dangling.toml", "no-such-file.toml")
    link("escape.toml", "../outside/a.geojson")
    os.makedirs(os.path.join(CASES, "folder.toml"))
    write("folder.toml/.keep", "")
    lines.append("mkfifo fifo.toml")
    for n in ("zero.toml", "null.toml", "dangling.toml", "folder.toml", "fifo.toml", "missing.toml"):
        case("validate", n)
    case("plan", "zero.toml")
    case("build", "fifo.toml")
    case("fmt", "zero.toml")
    case("validate", "wrong_ext.yaml", "schema_version: 1\n")
    case("validate", "empty.toml", "")
    case("validate", "binary.toml", "\x00\x01\x02\xff\xfe garbage\n")
    case("validate", "only_comment.toml", "# nothing here\n")

    # ---- numbers: ranges, inf, nan, overflow
    for tag, dz in [("1e300", "1e300"), ("4e38", "4e38"), ("m1e300", "-1e300"), ("100001", "100001.0"),
                    ("m100001", "-100001"), ("inf", "inf"), ("minf", "-inf"), ("nan", "nan"),
                    ("int_overflow", "99999999999999999999"), ("float_overflow", "1e400"), ("string", '"5"'),
                    ("bool", "true"), ("array", "[1.0]"), ("date", "1979-05-27")]:
        case("validate", f"num/dz_{tag}.toml", offset(dz=dz))
    case("build", "num/dz_1e300.toml")
    case("plan", "num/dz_4e38.toml")
    for tag, b in [("1e300", "1e300"), ("10001", "10001.0"), ("neg", "-1.0"), ("nan", "nan")]:
        case("validate", f"num/blend_{tag}.toml", offset(extra=f"blend = {b}"))
    case("validate", "num/defaults_blend_1e300.toml", HEAD + "\n[defaults]\nblend = 1e300\n" + offset()[len(HEAD):])
    for tag, h in [("1e300", "1e300"), ("m1e6", "-1e6"), ("4e38", "4e38"), ("inf", "inf"), ("bad_rule", '"lowest"')]:
        case("validate", f"num/height_{tag}.toml", flatten(height=h))
    case("build", "num/height_1e300.toml")
    for tag, z in [("1e308", "1e308"), ("m2e5", "-200000.0"), ("inf", "inf"), ("string", '"ground"')]:
        case("validate", f"num/model_z_{tag}.toml", model(position=f"[536925.0, 6475125.0, {z}]"))
    case("build", "num/model_z_1e308.toml")
    for tag, x in [("x_1e300", "[1e300, 6475125.0, 0.0]"), ("x_nan", "[nan, 6475125.0, 0.0]"),
                   ("two_values", "[536925.0, 6475125.0]"), ("four_values", "[1.0, 2.0, 3.0, 4.0]")]:
        case("validate", f"num/position_{tag}.toml", model(position=x))
    for tag, v in [("1e39", "1e39"), ("m1e39", "-1e39"), ("100001", "100001.0")]:
        case("validate", f"num/z_offset_{tag}.toml", model(extra=f"z_offset = {v}"))
    for tag, v in [("1e300", "1e300"), ("zero", "0.0"), ("neg", "-1.0"), ("tiny", "1e-5"), ("huge", "1e5"),
                   ("vector_1e300", "[1.0, 1.0, 1e300]"), ("vector_zero", "[1.0, 0.0, 1.0]"),
                   ("two", "[1.0, 1.0]")]:
        case("validate", f"num/scale_{tag}.toml", model(extra=f"scale = {v}"))
    case("plan", "num/scale_1e300.toml")
    for tag, t in [("margin_1e300", "margin = 1e300"), ("margin_10001", "margin = 10001.0"),
                   ("blend_1e300", "blend = 1e300"), ("height_1e300", "height = 1e300")]:
        case("validate", f"num/clear_{tag}.toml", model(tables=f"[edit.clear_footprint]\n{t}\n"))
    for tag, t in [("ratio_zero", "ratio = 0.0"), ("ratio_2", "ratio = 2.0"), ("error_1e300", "error = 1e300")]:
        case("validate", f"num/simplify_{tag}.toml", model(tables=f"[edit.simplify]\n{t}\n"))
    for tag, t in [("heading_1e300", "heading = 1e300"), ("heading_361", "heading = 361.0"),
                   ("pitch_91", "pitch = 91.0"), ("roll_nan", "roll = nan"), ("min_level_m1", "min_level = -1"),
                   ("min_level_31", "min_level = 31"), ("min_level_float", "min_level = 3.5")]:
        case("validate", f"num/{tag}.toml", model(extra=t))
    for tag, v in [("2", "2"), ("0", "0"), ("float", "1.0"), ("string", '"1"')]:
        case("validate", f"num/schema_version_{tag}.toml", offset().replace("schema_version = 1", f"schema_version = {v}"))
    case("validate", "num/order_float.toml", offset(extra="order = 1e300"))
    case("validate", "num/patch_origin_z.toml", patch("models/ok.obj", "origin = [536925.0, 6475125.0, 1e300]"))
    case("validate", "num/vertex_1e300.toml", offset(footprint="polygon = [[1e300, 0.0], [1.0, 0.0], [1.0, 1.0]]"))
    case("validate", "num/vertex_nan.toml", offset(footprint="polygon = [[nan, 0.0], [1.0, 0.0], [1.0, 1.0]]"))

    # ---- ids and strings
    for tag, v in [("nul", '"a\\u0000b"'), ("esc", '"a\\u001bb"'), ("del", '"a\\u007fb"'), ("newline", '"a\\nb"'),
                   ("tab", '"a\\tb"'), ("datetime", "1979-05-27T07:32:00Z"), ("local_date", "1979-05-27"),
                   ("local_time", "07:32:00"), ("integer", "5"), ("float", "1.5"), ("bool", "true"),
                   ("array", '["a"]'), ("table", "{ a = 1 }"), ("empty", '""'), ("space", '"a b"'),
                   ("slash", '"a/b"'), ("colon", '"a:b"'), ("dotdot", '"../x"')]:
        case("validate", f"id/{tag}.toml", offset(eid=v))
    case("validate", "id/duplicate.toml", offset() + offset()[len(HEAD):])
    for tag, v in [("nul", '"a\\u0000b"'), ("datetime", "1979-05-27T07:32:00Z"), ("float", "1.5"),
                   ("array", "[1]"), ("bool", "false"), ("esc", '"\\u001b[31m"')]:
        case("validate", f"id/feature_id_{tag}.toml",
             offset(footprint=f'geojson = "geo/good.geojson"\nfeature_id = {v}'))
    for key in ("name", "description"):
        case("validate", f"id/{key}_nul.toml", offset().replace(HEAD, HEAD + f'{key} = "x\\u0000y"\n'))
    case("validate", "id/note_nul.toml", offset(extra='note = "x\\u0000y"'))
    case("validate", "id/crs_nul.toml", offset().replace('"EPSG:3006+5613"', '"EPSG:3006\\u0000+5613"'))
    case("validate", "id/kind_nul.toml", offset().replace('kind = "offset"', 'kind = "off\\u0000set"'))
    xml_head = '<?xml version="1.0"?>\n<r3dm_edit schema_version="1">\n  <crs>EPSG:3006+5613</crs>\n'
    xml_fp = ("    <footprint><polygon><point>536900 6475100</point><point>536950 6475100</point>"
              "<point>536950 6475150</point></polygon></footprint>\n")

    def xml_edit(eid='"e"', body="    <dz>1</dz>\n"):
        return f'{xml_head}  <edit id={eid} kind="offset">\n{body}{xml_fp}  </edit>\n</r3dm_edit>\n'

    case("validate", "xml/id_nul.xml", xml_edit(eid='"a&#0;b"'))
    case("validate", "xml/id_control.xml", xml_edit(eid='"a&#1;b"'))
    case("validate", "xml/id_esc.xml", xml_edit(eid='"a&#27;b"'))
    case("validate", "xml/dz_1e300.xml", xml_edit(body="    <dz>1e300</dz>\n"))
    case("validate", "xml/dz_inf.xml", xml_edit(body="    <dz>INF</dz>\n"))
    case("validate", "xml/dz_nan.xml", xml_edit(body="    <dz>NaN</dz>\n"))
    case("validate", "xml/dz_hex.xml", xml_edit(body="    <dz>0x10</dz>\n"))
    case("validate", "xml/dz_text.xml", xml_edit(body="    <dz>one</dz>\n"))
    case("validate", "xml/billion_laughs.xml",
         '<?xml version="1.0"?>\n<!DOCTYPE r3dm_edit [\n <!ENTITY a "aaaaaaaaaa">\n <!ENTITY b "&a;&a;&a;&a;&a;&a;">\n'
         ' <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;">\n]>\n<r3dm_edit schema_version="1"><name>&c;</name></r3dm_edit>\n')
    case("validate", "xml/deep.xml", xml_head + "<a>" * 20000 + "</a>" * 20000 + "\n</r3dm_edit>\n")
    case("validate", "xml/unclosed.xml", xml_head + "  <edit id=\"e\" kind=\"offset\">\n")
    case("validate", "xml/wrong_root.xml", '<?xml version="1.0"?>\n<manifest schema_version="1"/>\n')
    case("validate", "xml/duplicate_attribute.xml", xml_edit(eid='"a" id="b"'))
    case("validate", "xml/not_xml.xml", "this is not xml\n")
    case("validate", "xml/bad_utf8.xml", "")
    write("xml_bad_utf8.xml", (xml_head + "  <name>").encode() + b"\xff\xfe" + b"</name>\n</r3dm_edit>\n", "wb")
    case("validate", "xml/external_entity.xml",
         '<?xml version="1.0"?>\n<!DOCTYPE r3dm_edit [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
         '<r3dm_edit schema_version="1"><name>&x;</name></r3dm_edit>\n')
    case("validate", "xml/geojson_outside.xml",
         f'{xml_head}  <edit id="e" kind="offset">\n    <dz>1</dz>\n    <footprint><geojson>../outside/a.geojson'
         '</geojson></footprint>\n  </edit>\n</r3dm_edit>\n')

    # ---- TOML syntax
    case("validate", "toml/unclosed_basic.toml", HEAD + 'name = "abc\n')
    case("validate", "toml/unclosed_literal.toml", HEAD + "name = 'abc\n")
    case("validate", "toml/unclosed_multiline.toml", HEAD + 'description = """abc\n')
    case("validate", "toml/unclosed_array.toml", HEAD + "name = [1, 2\n")
    case("validate", "toml/unclosed_header.toml", HEAD + "[[edit\n")
    case("validate", "toml/duplicate_key.toml", HEAD + 'name = "a"\nname = "b"\n')
    case("validate", "toml/bad_escape.toml", HEAD + 'name = "\\q"\n')
    case("validate", "toml/deep_arrays.toml", HEAD + "name = " + "[" * 5000 + "]" * 5000 + "\n")
    case("validate", "toml/deep_tables.toml", HEAD + "name = " + "{a=" * 5000 + "1" + "}" * 5000 + "\n")
    case("validate", "toml/bad_utf8.toml", "")
    write("toml_bad_utf8.toml", (HEAD + 'name = "').encode() + b"\xff\xfe" + b'"\n', "wb")
    case("validate", "toml/key_without_value.toml", HEAD + "name =\n")
    case("validate", "toml/long_line.toml", HEAD + 'name = "' + "x" * 200000 + '"\ndz = \n')
    case("validate", "toml/edit_not_table.toml", HEAD + "edit = 5\n")
    case("validate", "toml/edit_single_table.toml", HEAD + '[edit]\nid = "e"\n')
    case("validate", "toml/edits_mixed.toml", HEAD + 'edit = [5, "x"]\n')
    case("validate", "toml/unknown_kind.toml", offset().replace('kind = "offset"', 'kind = "teleport"'))
    case("validate", "toml/missing_kind.toml", offset().replace('kind = "offset"\n', ""))

    # ---- footprints
    case("validate", "fp/bowtie.toml", offset(footprint="polygon = [[536900.0, 6475100.0], [536950.0, 6475150.0], "
                                                        "[536950.0, 6475100.0], [536900.0, 6475150.0]]"))
    case("validate", "fp/zero_area.toml",
         offset(footprint="polygon = [[536900.0, 6475100.0], [536950.0, 6475100.0], [536925.0, 6475100.0]]"))
    case("validate", "fp/two_points.toml", offset(footprint="polygon = [[536900.0, 6475100.0], [536950.0, 6475100.0]]"))
    case("validate", "fp/point_three_values.toml", offset(footprint="polygon = [[1.0, 2.0, 3.0], [1.0, 0.0], [0.0, 1.0]]"))
    case("validate", "fp/point_strings.toml", offset(footprint='polygon = [["a", "b"], [1.0, 0.0], [0.0, 1.0]]'))
    case("validate", "fp/polygon_and_wkt.toml", offset(footprint=f'polygon = {POLY}\nwkt = "POLYGON EMPTY"'))
    case("validate", "fp/none.toml", offset(footprint='crs = "EPSG:3006"'))
    case("validate", "fp/hole_outside.toml", offset(footprint=f"polygon = {POLY}\nholes = [[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]]"))
    case("validate", "fp/hole_crossing.toml",
         offset(footprint=f"polygon = {POLY}\nholes = [[[536940.0, 6475110.0], [536960.0, 6475110.0], [536960.0, 6475120.0]]]"))
    case("validate", "fp/holes_overlap.toml",
         offset(footprint=f"polygon = {POLY}\nholes = [[[536910.0, 6475110.0], [536930.0, 6475110.0], [536930.0, 6475130.0]],"
                          " [[536912.0, 6475111.0], [536931.0, 6475111.0], [536931.0, 6475131.0]]]"))
    big = [[536900.0 + 40 * (i % 2), 6475100.0 + 50 * i / 5000] for i in range(5000)]
    case("validate", "fp/zigzag_5000.toml", offset(footprint="polygon = " + json.dumps(big)))
    for tag, w in [("garbage", "hello"), ("unclosed", "POLYGON((0 0, 1 0, 1 1"), ("empty", "POLYGON EMPTY"),
                   ("nested", "POLYGON" + "(" * 10000), ("huge_number", "POLYGON((0 0, 1e400 0, 1 1, 0 0))"),
                   ("not_closed", "POLYGON((536900 6475100, 536950 6475100, 536950 6475150))"),
                   ("point", "POINT(1 2)"), ("nul", "POLYGON((0 0,\\u0000 1 0, 1 1, 0 0))")]:
        case("validate", f"fp/wkt_{tag}.toml", offset(footprint=f'wkt = "{w}"'))
    for tag, c in [("unknown", "EPSG:99999999"), ("empty", ""), ("garbage", "+proj=nonsense"),
                   ("long", "EPSG:" + "9" * 5000)]:
        case("validate", f"fp/crs_{tag}.toml", offset().replace('"EPSG:3006+5613"', json.dumps(c)))

    # ---- GeoJSON
    geo("good.geojson", fc(square()))
    geo("two.geojson", {"type": "FeatureCollection", "features": [fc(square(), fid=f"f{i}")["features"][0] for i in range(7)]})
    geo("swapped.geojson", fc([[[b, a] for a, b in square()[0]]]))
    geo("invalid.geojson", '{"type": "FeatureCollection", "features": [')
    geo("empty.geojson", "")
    geo("vrt.geojson", '<OGRVRTDataSource><OGRVRTLayer name="p"><SrcDataSource>../../outside/p.csv</SrcDataSource>'
                       '</OGRVRTLayer></OGRVRTDataSource>\n')
    geo("csv.geojson", "WKT,id\n\"POLYGON((0 0,1 0,1 1,0 0))\",1\n")
    geo("vsi.geojson", '{"type":"FeatureCollection","features":[]}')
    geo("point.geojson", fc([LON, LAT], geom="Point"))
    geo("line.geojson", fc([[LON, LAT], [LON + 0.001, LAT]], geom="LineString"))
    geo("null_geometry.geojson", '{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":null}]}')
    geo("no_features.geojson", '{"type":"FeatureCollection","features":[]}')
    geo("features_not_array.geojson", '{"type":"FeatureCollection","features":5}')
    geo("string_coords.geojson", '{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},'
                                 '"geometry":{"type":"Polygon","coordinates":[[["a","b"],["c","d"],["e","f"]]]}}]}')
    geo("huge_coords.geojson", fc([[[1e300, 0], [1, 0], [1, 1], [1e300, 0]]]))
    geo("out_of_range.geojson", fc([[[200, 95], [201, 95], [201, 96], [200, 95]]]))
    geo("bowtie.geojson", fc([[[LON, LAT], [LON + 0.001, LAT + 0.001], [LON + 0.001, LAT], [LON, LAT + 0.001], [LON, LAT]]]))
    geo("unclosed.geojson", fc([[[LON, LAT], [LON + 0.001, LAT], [LON + 0.001, LAT + 0.001]]]))
    geo("two_points.geojson", fc([[[LON, LAT], [LON + 0.001, LAT]]]))
    geo("unknown_crs.geojson", fc(square(), crs="urn:ogc:def:crs:EPSG::99999999"))
    geo("projected_no_crs.geojson", fc([[[536900, 6475100], [536950, 6475100], [536950, 6475150], [536900, 6475100]]]))
    geo("hole_outside.geojson", fc([square()[0], [[0, 0], [0.001, 0], [0.001, 0.001], [0, 0]]]))
    geo("deep.geojson", "[" * 20000 + "]" * 20000)
    geo("nul.geojson", '{"type":"FeatureCollection",\x00"features":[]}')
    many = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "id": f"k{i}", "properties": {},
         "geometry": {"type": "Polygon", "coordinates": square(0.00001, LON + (i % 100) * 0.00003, LAT + (i // 100) * 0.00003)}}
        for i in range(2000)]}
    geo("many_features.geojson", many)
    for name in ["invalid", "empty", "vrt", "csv", "point", "line", "null_geometry", "no_features", "features_not_array",
                 "string_coords", "huge_coords", "out_of_range", "bowtie", "unclosed", "two_points", "unknown_crs",
                 "projected_no_crs", "hole_outside", "deep", "nul", "many_features", "good"]:
        case("validate", f"geo_{name}.toml", offset(footprint=f'geojson = "geo/{name}.geojson"'))
    case("plan", "geo_swapped.toml", offset(footprint='geojson = "geo/swapped.geojson"'))
    case("validate", "geo_swapped.toml")  # the file itself is fine; plan says the axes look swapped
    case("plan", "geo_many_features.toml")
    case("validate", "geo_crs_override.toml", offset(footprint='crs = "EPSG:3006"\ngeojson = "geo/projected_no_crs.geojson"'))
    case("validate", "geo_unknown_feature.toml", offset(footprint='geojson = "geo/two.geojson"\nfeature_id = "nope"'))
    case("validate", "geo_property_no_value.toml", offset(footprint='geojson = "geo/good.geojson"\nproperty = "name"'))
    case("validate", "geo_filter_no_match.toml",
         offset(footprint='geojson = "geo/good.geojson"\nproperty = "name"\nvalue = "x"'))
    link("geo/link_outside.geojson", "../../outside/a.geojson")
    link("geo/link_zero.geojson", "/dev/zero")
    link("geo/link_etc.geojson", "/etc/passwd")
    link("geo/link_dangling.geojson", "nowhere.geojson")
    link("linked_folder", "../outside")
    os.makedirs(os.path.join(CASES, "geo/folder.geojson"))
    write("geo/folder.geojson/.keep", "")
    lines.append("mkfifo geo/fifo.geojson")
    for name, path in [("link_outside", "geo/link_outside.geojson"), ("link_zero", "geo/link_zero.geojson"),
                       ("link_etc", "geo/link_etc.geojson"), ("link_dangling", "geo/link_dangling.geojson"),
                       ("linked_folder", "linked_folder/a.geojson"), ("folder", "geo/folder.geojson"),
                       ("fifo", "geo/fifo.geojson"), ("dotdot", "../outside/a.geojson"),
                       ("absolute", "/etc/passwd"), ("empty_path", ""), ("dot", "."),
                       ("vsicurl", "/vsicurl/http://localhost/a.geojson"), ("nul_path", "a\\u0000b.geojson")]:
        case("validate", f"geo_{name}.toml", offset(footprint=f'geojson = "{path}"'))

    # ---- models
    tri = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n"
    write("models/ok.obj", tri + "f 1 2 3\nf 1 2 4\n")
    objs = {
        "index_big": tri + "f 1 2 99999999\n", "index_negative": tri + "f -1 -2 -999999\n", "index_zero": tri + "f 0 1 2\n",
        "index_text": tri + "f 1 2 x\n", "index_float": tri + "f 1 2 3.5\n", "vt_range": tri + "vt 0 0\nf 1/1 2/2 3/1\n",
        "vn_range": tri + "vn 0 0 1\nf 1//1 2//2 3//1\n", "face_short": tri + "f 1 2\n", "v_nan": "v 0 nan 0\n" + tri,
        "v_inf": "v 0 1e999 0\n" + tri, "v_short": "v 0 0\n" + tri, "forward_ref": "f 1 2 3\n" + tri,
        "corner_parts": tri + "f 1/1/1/1 2 3\n", "mtl_dotdot": "mtllib ../../outside/x.mtl\n" + tri + "f 1 2 3\n",
        "mtl_absolute": "mtllib /etc/passwd\n" + tri + "f 1 2 3\n", "mtl_zero": "mtllib zero.mtl\n" + tri + "f 1 2 3\n",
        "mtl_texture_out": "mtllib tex_out.mtl\n" + tri + "f 1 2 3\n",
        "mtl_texture_abs": "mtllib tex_abs.mtl\n" + tri + "f 1 2 3\n",
        "mtl_link": "mtllib link.mtl\n" + tri + "f 1 2 3\n", "empty": "", "only_vertices": tri,
        "garbage": "\x00\x01\x02\x03binary\xff\n",
    }
    for name, text in objs.items():
        write(f"models/{name}.obj", text)
    link("models/zero.mtl", "/dev/zero")
    link("models/link.mtl", "../../outside/x.mtl")
    write("models/tex_out.mtl", "newmtl a\nmap_Kd ../../outside/tex.png\n")
    write("models/tex_abs.mtl", "newmtl a\nmap_Kd -s 1 1 1 /etc/passwd\n")
    for name in objs:
        case("validate", f"model_{name}.toml", model(source=f"models/{name}.obj"))
    for name in ("index_big", "index_negative", "only_vertices", "empty", "garbage"):
        case("plan", f"model_{name}.toml")
    case("build", "model_index_big.toml")
    write("models/proxy_abs.osg", "ProxyNode {\n  FileNameList 1 {\n    /etc/passwd.osgt\n  }\n  num_children 0\n}\n")
    write("models/proxy_rel.osg", "ProxyNode {\n  FileNameList 1 {\n    ../../outside/m.obj\n  }\n  num_children 0\n}\n")
    write("models/plod.osg", "PagedLOD {\n  FileNameList 1 {\n    /tmp/elsewhere.osgb\n  }\n  RangeList 1 {\n    0 1e9\n  }\n"
                             "  num_children 0\n}\n")
    write("models/image_out.osg", 'Geode {\n  StateSet {\n    textureUnit 0 {\n      GL_TEXTURE_2D ON\n      Texture2D {\n'
          '        file "../../outside/tex.png"\n      }\n    }\n  }\n  Geometry {\n    VertexArray 3 {\n      0 0 0\n'
          '      1 0 0\n      0 1 0\n    }\n    PrimitiveSets 1 {\n      DrawArrays TRIANGLES 0 3\n    }\n  }\n}\n')
    write("models/garbage.osgb", "\x00\x01garbage osgb\n")
    write("models/garbage.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999\nend_header\n")
    write("models/garbage.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n")
    write("models/garbage.3ds", "\x4d\x4d\xff\xff\xff\x7f")
    write("models/model.fbx", "fbx")
    for name in ("proxy_abs.osg", "proxy_rel.osg", "plod.osg", "image_out.osg", "garbage.osgb", "garbage.ply",
                 "garbage.stl", "garbage.3ds", "model.fbx"):
        case("plan", f"model_{name.replace('.', '_')}.toml", model(source=f"models/{name}"))
    link("models/link_zero.obj", "/dev/zero")
    link("models/link_outside.obj", "../../outside/m.obj")
    link("models/link_dangling.obj", "none.obj")
    os.makedirs(os.path.join(CASES, "models/folder.obj"))
    write("models/folder.obj/.keep", "")
    lines.append("mkfifo models/fifo.obj")
    for name, path in [("link_zero", "models/link_zero.obj"), ("link_outside", "models/link_outside.obj"),
                       ("link_dangling", "models/link_dangling.obj"), ("folder", "models/folder.obj"),
                       ("fifo", "models/fifo.obj"), ("dotdot", "../outside/m.obj"), ("absolute", "/etc/x.obj"),
                       ("linked_folder", "linked_folder/m.obj"), ("missing", "models/none.obj"), ("empty_path", "")]:
        case("validate", f"model_src_{name}.toml", model(source=path))
    case("plan", "model_src_fifo.toml")
    case("validate", "patch_index_big.toml", patch("models/index_big.obj"))
    case("validate", "patch_link_outside.toml", patch("models/link_outside.obj"))
    case("validate", "patch_fifo.toml", patch("models/fifo.obj"))
    case("validate", "patch_origin_terrain.toml", patch("models/ok.obj", 'origin = [1.0, 2.0, "terrain"]'))
    case("plan", "patch_garbage.toml", patch("models/garbage.osgb"))

    # --allow-outside-paths lifts containment (and only that)
    for c in ("validate geo_link_outside.toml", "validate geo_linked_folder.toml", "validate model_mtl_dotdot.toml",
              "validate model_src_link_outside.toml", "plan model_image_out_osg.toml", "plan model_proxy_rel_osg.toml",
              "validate model_src_link_zero.toml", "validate geo_vrt.toml", "plan model_index_big.toml"):
        lines.append(c + " --allow-outside-paths")
    with open(os.path.join(HERE, "cases.txt"), "w") as f:
        f.write("# Generated by make_cases.py: COMMAND MANIFEST [--FLAG...] [ENV=VALUE...], run in cases/; mkfifo PATH\n")
        f.write("\n".join(lines) + "\n")
    print(len([l for l in lines if not l.startswith("mkfifo")]), "cases")


if __name__ == "__main__":
    main()
