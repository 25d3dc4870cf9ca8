"""Pictures: `tabula render` (SVG structure, PNG output, program pictures, exit codes) and the rasteriser."""

from __future__ import annotations

import base64
import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from conftest import EXAMPLES_DIR, REPO
from test_maps import decode_png

from tabula.model.load import load_case
from tabula.session import Session
from tabula.picture import Poly, Rect, Scene, Text, scene_to_png, scene_to_svg, text_width, wrap

SVG = "{http://www.w3.org/2000/svg}"
HAS_DOT = shutil.which("dot") is not None


def classes(el: ET.Element) -> set[str]:
    return set(el.get("class", "").split())


def parse(path: Path) -> ET.Element:
    return ET.fromstring(path.read_text(encoding="utf-8"))


def find(root: ET.Element, tag: str, cls: str) -> list[ET.Element]:
    return [el for el in root.iter(f"{SVG}{tag}") if cls in classes(el)]


@pytest.fixture(scope="module")
def spill_svg(tmp_path_factory) -> ET.Element:
    from tabula.cli import main

    out = tmp_path_factory.mktemp("render") / "spill.svg"
    assert main(["render", str(EXAMPLES_DIR / "spill.json"), "-o", str(out)]) == 0
    return parse(out)


@pytest.fixture(scope="module")
def spill_session() -> Session:
    return Session.from_case(load_case(EXAMPLES_DIR / "spill.json"))


# ---------------------------------------------------------------- the map picture


def test_one_polygon_per_region(spill_svg):
    case = load_case(EXAMPLES_DIR / "spill.json")
    regions = find(spill_svg, "polygon", "region")
    assert [p.get("data-region") for p in regions] == list(case.world.region_names)
    assert [p.get("data-region") for p in regions if p.get("data-avoid") == "true"] == ["spill"]
    labels = {t.text for t in find(spill_svg, "text", "region-label")}
    assert {"cashiers", "aisle_2", "beverages_section", "spill (avoid)"} <= labels


def test_one_sketch_polyline_per_recording(spill_svg):
    sketches = find(spill_svg, "polyline", "sketch")
    assert [s.get("data-recording") for s in sketches] == ["0", "1", "2"]
    assert [s.get("data-regions") for s in sketches] == [
        "cashiers → aisle_2 → meat_section → beverages_section",
        "beverages_section → beverages_section",
        "beverages_section → cashiers",
    ]
    case = load_case(EXAMPLES_DIR / "spill.json")
    for sketch, rec in zip(sketches, case.recordings):
        assert len(sketch.get("points").split()) == len(rec.sketch.points)
    assert len(find(spill_svg, "circle", "sketch-start")) == 3


def test_numbered_steps_at_the_visited_regions(spill_svg, spill_session):
    program = spill_session.program
    states = [s for s in program.states if s.id != "start"]
    on_map = [c for c in find(spill_svg, "circle", "step") if "panel-step" not in classes(c)]
    assert [c.get("data-step") for c in on_map] == [str(n) for n in range(1, len(states) + 1)]
    assert [c.get("data-location") for c in on_map] == [s.location for s in states]
    labels = [t.text for t in find(spill_svg, "text", "step-label") if "panel-step-label" not in classes(t)]
    assert labels == [str(n) for n in range(1, len(states) + 1)]
    captions = {t.get("data-step"): t.text for t in find(spill_svg, "text", "step-caption")}
    assert captions["4"].startswith('say("Please avoid the spill')
    assert all(c.get("data-location") != "spill" for c in on_map), "the robot never goes to the spill"


def test_panel_reads_the_program_out(spill_svg):
    panel = [t.text for t in spill_svg.iter(f"{SVG}text") if classes(t) & {"panel", "panel-head"}]
    assert "Recording 1: the main program" in panel
    assert "Recording 2: a branch at step 3 (beverages_section)" in panel
    assert "when someone approaches at step 3 (beverages_section):" in panel
    assert any(line.startswith("when it hears “go home”") for line in panel)
    assert [line for line in panel if line.startswith("then ")] == [
        "then wait for a branch below", "then continue at step 3 (beverages_section)", "then stop"]


def test_map_is_embedded_as_a_png(spill_svg):
    (image,) = find(spill_svg, "image", "map")
    href = image.get("href")
    assert href.startswith("data:image/png;base64,")
    header, rows = decode_png(base64.b64decode(href.split(",", 1)[1]))
    assert header["colour"] == 3 and len(rows) == header["height"]
    # the crop keeps the map's aspect: pixels are square on the canvas
    assert float(image.get("width")) / header["width"] == pytest.approx(
        float(image.get("height")) / header["height"], rel=1e-3)


def test_svg_is_deterministic(tmp_path, run_cli):
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    assert run_cli("render", EXAMPLES_DIR / "tidy.json", "-o", a).code == 0
    assert run_cli("render", EXAMPLES_DIR / "tidy.json", "-o", b).code == 0
    assert a.read_bytes() == b.read_bytes()


def test_svg_goes_to_stdout_without_output(run_cli):
    result = run_cli("render", EXAMPLES_DIR / "groceries.json")
    assert result.code == 0
    root = ET.fromstring("\n".join(result.out))
    assert root.tag == f"{SVG}svg" and len(find(root, "polygon", "region")) == 5


def test_png_matches_the_svg_canvas(tmp_path, run_cli):
    svg, png = tmp_path / "g.svg", tmp_path / "g.png"
    assert run_cli("render", EXAMPLES_DIR / "groceries.json", "-o", svg).code == 0
    assert run_cli("render", EXAMPLES_DIR / "groceries.json", "-o", png).code == 0
    header, rows = decode_png(png.read_bytes())
    root = parse(svg)
    assert (header["width"], header["height"]) == (int(root.get("width")), int(root.get("height")))
    assert header["colour"] == 2 and len(set(rows)) > 50, "a real picture, not a blank canvas"
    again = tmp_path / "again.png"
    assert run_cli("render", EXAMPLES_DIR / "groceries.json", "-o", again).code == 0
    assert again.read_bytes() == png.read_bytes()


def test_no_trace_draws_no_steps(tmp_path, run_cli):
    out = tmp_path / "t.svg"
    assert run_cli("render", EXAMPLES_DIR / "tidy.json", "--no-trace", "-o", out).code == 0
    root = parse(out)
    assert not find(root, "circle", "step") and len(find(root, "polyline", "sketch")) == 1


def test_region_name_sketches_are_drawn_through_the_regions(tmp_path, run_cli):
    case = json.loads((EXAMPLES_DIR / "groceries.json").read_text(encoding="utf-8"))
    case["recordings"][0]["sketch"] = ["home base", "garage", "kitchen", "garage"]
    case["map"]["image"] = str(EXAMPLES_DIR / "maps" / "map_small.pgm")
    path, out = tmp_path / "regions.json", tmp_path / "regions.svg"
    path.write_text(json.dumps(case), encoding="utf-8")
    assert run_cli("render", path, "-o", out).code == 0
    (sketch,) = find(parse(out), "polyline", "sketch")
    assert sketch.get("data-kind") == "regions" and len(sketch.get("points").split()) == 4


# ---------------------------------------------------------------- exit codes and errors


def test_unknown_picture_extension_is_bad_input(tmp_path, run_cli):
    result = run_cli("render", EXAMPLES_DIR / "tidy.json", "-o", tmp_path / "t.gif")
    assert result.code == 2 and len(result.err) == 1 and ".svg or .png" in result.err[0]
    assert not list(tmp_path.iterdir())


def test_sketch_off_the_map_is_bad_input(tmp_path, run_cli):
    case = json.loads((EXAMPLES_DIR / "tidy.json").read_text(encoding="utf-8"))
    case["recordings"][0]["sketch"]["polyline"].insert(1, [-60.0, -22.5])
    case["map"]["image"] = str(EXAMPLES_DIR / "maps" / "map_small.pgm")
    path = tmp_path / "off.json"
    path.write_text(json.dumps(case), encoding="utf-8")
    result = run_cli("render", path, "-o", tmp_path / "off.svg")
    assert result.code == 2 and len(result.err) == 1
    assert "recordings[0].sketch.polyline[1]" in result.err[0] and "off the map" in result.err[0]
    assert not (tmp_path / "off.svg").exists()


def test_missing_map_image_is_bad_input(tmp_path, run_cli):
    case = json.loads((EXAMPLES_DIR / "tidy.json").read_text(encoding="utf-8"))
    path = tmp_path / "nomap.json"  # maps/map_small.pgm is not next to it
    path.write_text(json.dumps(case), encoding="utf-8")
    result = run_cli("render", path)
    assert result.code == 2 and "map.image" in result.err[0] and "no such map image" in result.err[0]


def test_nothing_to_draw_is_bad_input(run_cli):
    result = run_cli("render", REPO / "tests" / "reference" / "cases" / "T1_groceries.json")
    assert result.code == 2 and "nothing to draw" in result.err[0]


def test_no_admissible_trace_still_draws_and_exits_1(tmp_path, run_cli):
    case = json.loads((EXAMPLES_DIR / "tidy.json").read_text(encoding="utf-8"))
    case["recordings"][0]["utterance"] = "Tell the story of Cinderella."
    case["map"]["image"] = str(EXAMPLES_DIR / "maps" / "map_small.pgm")
    path, out = tmp_path / "story.json", tmp_path / "story.svg"
    path.write_text(json.dumps(case), encoding="utf-8")
    result = run_cli("render", path, "-o", out)
    assert result.code == 1 and "no admissible trace" in result.err[-1]
    texts = [t.text for t in parse(out).iter(f"{SVG}text")]
    assert any(t and t.startswith("no program:") for t in texts)


# ---------------------------------------------------------------- program pictures


@pytest.mark.skipif(not HAS_DOT, reason="graphviz is not installed")
def test_program_picture_svg_and_png(tmp_path, run_cli, spill_session):
    svg, png = tmp_path / "p.svg", tmp_path / "p.png"
    assert run_cli("render", EXAMPLES_DIR / "spill.json", "--program", "-o", svg).code == 0
    root = parse(svg)
    texts = " ".join(t.text or "" for t in root.iter(f"{SVG}text"))
    for state in spill_session.program.states:
        assert state.location in texts
    assert "approach" in texts and 'hear "go home"' in texts
    assert run_cli("render", EXAMPLES_DIR / "spill.json", "--program", "-o", png).code == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_program_picture_without_graphviz_is_a_clear_error(tmp_path, run_cli, monkeypatch):
    import tabula.picture.automaton as picture

    monkeypatch.setattr(picture.shutil, "which", lambda name: None)
    result = run_cli("render", EXAMPLES_DIR / "groceries.json", "--program", "-o", tmp_path / "p.svg")
    assert result.code == 2 and len(result.err) == 1 and "graphviz is not installed" in result.err[0]
    assert not (tmp_path / "p.svg").exists()


# ---------------------------------------------------------------- the pictures in docs/


@pytest.mark.parametrize("name", ["groceries", "spill", "hospital", "tidy"])
def test_docs_pictures_are_up_to_date(name):
    """docs/pictures/NAME.svg is what `python tools/regen.py pictures` draws today."""
    from tabula.commands.render import picture_files

    committed = REPO / "docs" / "pictures" / f"{name}.svg"
    fresh = picture_files(EXAMPLES_DIR / f"{name}.json", committed.parent, program=False, png=False)
    assert committed.read_bytes() == fresh[committed], "run: python tools/regen.py pictures"
    for suffix in (".png", "-program.svg"):
        if name != "hospital" or suffix == ".png":
            assert (committed.parent / f"{name}{suffix}").is_file()


# ---------------------------------------------------------------- the rasteriser


def test_rasteriser_fills_polygons_strokes_lines_and_draws_text():
    scene = Scene(width=60, height=40)
    scene.add(Rect(0, 0, 20, 20, fill=(255, 0, 0)))
    scene.add(Poly(((30, 0), (50, 0), (30, 20)), fill=(0, 0, 255), stroke=None))
    scene.add(Poly(((0, 30), (60, 30)), closed=False, stroke=(0, 128, 0), stroke_width=4))
    scene.add(Text(40, 39, "i", size=1, fill=(0, 0, 0)))
    header, rows = decode_png(scene_to_png(scene))
    pixel = lambda x, y: tuple(rows[y][3 * x : 3 * x + 3])  # noqa: E731
    assert pixel(10, 10) == (255, 0, 0) and pixel(25, 10) == (255, 255, 255)
    assert pixel(33, 3) == (0, 0, 255) and pixel(48, 18) == (255, 255, 255), "only the triangle's half is filled"
    assert pixel(10, 30) == (0, 128, 0) and pixel(10, 26) == (255, 255, 255)
    # the "i" (Pillow's font, 10 px, a stem about a pixel wide): ink in its box under the green line, white beside it
    stem = [pixel(x, y) for x in range(40, 40 + int(text_width("i", 1)) + 1) for y in range(33, 40)]
    assert min(sum(p) for p in stem) < 3 * 170 and pixel(47, 36) == (255, 255, 255)


def test_svg_escapes_text():
    svg = scene_to_svg(Scene(width=10, height=10, items=[Text(0, 9, 'say("a & b") <x>')]))
    (text,) = ET.fromstring(svg).iter(f"{SVG}text")
    assert text.text == 'say("a & b") <x>'


def test_wrap_respects_the_width():
    lines = wrap("when someone approaches the aisle say please avoid the spill", text_width("x" * 20, 2), 2)
    assert all(len(line) <= 20 for line in lines) and " ".join(lines).split() == (
        "when someone approaches the aisle say please avoid the spill".split())
    assert wrap("a" * 45, text_width("a" * 20, 2), 2) == ["a" * 20, "a" * 20, "a" * 5]  # proportional font


# ---------------------------------------------------------------- what the pictures show


@pytest.fixture(scope="module")
def drawn(tmp_path_factory) -> dict[str, tuple[ET.Element, "object"]]:
    """Every example's map picture: the SVG's root and the PNG (as a Pillow image)."""
    from io import BytesIO

    from PIL import Image

    from tabula.commands.render import picture_files

    out = {}
    for name in ("groceries", "spill", "hospital", "tidy"):
        files = picture_files(EXAMPLES_DIR / f"{name}.json", tmp_path_factory.mktemp(name), program=False)
        svg, png = (next(data for path, data in files.items() if path.suffix == s) for s in (".svg", ".png"))
        out[name] = (ET.fromstring(svg), Image.open(BytesIO(png)).convert("RGB"))
    return out


EXAMPLE_NAMES = ["groceries", "spill", "hospital", "tidy"]
MAP_LABELS = ("region-label", "region-objects", "step-caption", "scale-label")


def text_box(el: ET.Element) -> tuple[float, float, float, float]:
    """The box an SVG text element covers: its pinned width, a font size above and below its baseline."""
    x, y, size = float(el.get("x")), float(el.get("y")), float(el.get("font-size"))
    width = float(el.get("textLength"))
    left = x - {"start": 0, "middle": width / 2, "end": width}[el.get("text-anchor", "start")]
    return left, y - 0.8 * size, left + width, y + 0.2 * size


def polyline(el: ET.Element):
    from shapely.geometry import LineString

    return LineString([tuple(map(float, p.split(","))) for p in el.get("points").split()])


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_svg_and_png_canvases_have_equal_size(drawn, name):
    root, png = drawn[name]
    assert png.size == (int(root.get("width")), int(root.get("height")))


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_map_labels_are_inside_the_map_and_off_the_sketch_lines(drawn, name):
    from shapely.geometry import box

    root, _ = drawn[name]
    (border,) = find(root, "rect", "map-border")
    frame = box(float(border.get("x")), float(border.get("y")), float(border.get("x")) + float(border.get("width")),
                float(border.get("y")) + float(border.get("height")))
    lines = [polyline(p).buffer(float(p.get("stroke-width")) / 2) for p in find(root, "polyline", "sketch")]
    labels = [(t.text, box(*text_box(t))) for cls in MAP_LABELS for t in find(root, "text", cls)]
    assert len(labels) >= 6
    for text, shape in labels:
        assert frame.contains(shape), f"{text!r} reaches outside the map"
        assert not any(shape.intersects(line) for line in lines), f"{text!r} is drawn over a sketch line"
    for i, (text, shape) in enumerate(labels):
        for other, second in labels[i + 1 :]:
            assert shape.intersection(second).area < 1.0, f"{text!r} overlaps {other!r}"


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_png_draws_the_labels_where_the_svg_puts_them(drawn, name):
    root, png = drawn[name]
    for el in find(root, "text", "region-label"):
        x0, y0, x1, y1 = text_box(el)
        inside = png.crop((round(x0), round(y0), round(x1), round(y1))).convert("L")
        assert inside.getextrema()[0] < 90, f"no dark ink where {el.text!r} should be"
        left = png.crop((round(x0) - 14, round(y0) + 4, round(x0) - 4, round(y1) - 4)).convert("L")
        right = png.crop((round(x1) + 4, round(y0) + 4, round(x1) + 14, round(y1) - 4)).convert("L")
        # just outside the text's box there is no black ink (walls are dark grey, (60, 60, 66))
        assert left.getextrema()[0] > 40 and right.getextrema()[0] > 40, f"{el.text!r} is wider in the PNG"


def region_fill_points(root: ET.Element):
    """Per ordinary region: its fill colour and opacity and a point well inside it, clear of labels, lines, marks."""
    from shapely.geometry import Point, Polygon, box

    taken = [box(*text_box(t)).buffer(4) for t in root.iter(f"{SVG}text")]
    taken += [polyline(p).buffer(8) for p in root.iter(f"{SVG}polyline")]
    taken += [Point(float(c.get("cx")), float(c.get("cy"))).buffer(float(c.get("r")) + 4)
              for c in root.iter(f"{SVG}circle")]
    for el in find(root, "polygon", "region"):
        if el.get("data-avoid"):
            continue
        shape = Polygon([tuple(map(float, p.split(","))) for p in el.get("points").split()]).buffer(-6)
        x0, y0, x1, y1 = shape.bounds
        for k in range(400):
            p = Point(x0 + (x1 - x0) * ((k % 20) + 0.5) / 20, y0 + (y1 - y0) * ((k // 20) + 0.5) / 20)
            if shape.contains(p) and not any(t.contains(p) for t in taken):
                fill = tuple(int(el.get("fill")[i : i + 2], 16) for i in (1, 3, 5))
                yield el.get("data-region"), fill, float(el.get("fill-opacity", "1")), p
                break


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_png_fills_each_region_with_its_colour(drawn, name):
    from tabula.sketch.maps import MAP_COLOURS

    root, png = drawn[name]
    points = list(region_fill_points(root))
    assert len(points) >= 4
    for region, fill, alpha, p in points:
        assert 0 < alpha < 1
        got = png.getpixel((int(p.x), int(p.y)))
        blends = [tuple(round((1 - alpha) * m + alpha * f) for m, f in zip(ground, fill)) for ground in MAP_COLOURS]
        assert any(max(abs(a - b) for a, b in zip(got, blend)) <= 2 for blend in blends), (
            f"{region} at {p}: {got} is not its fill {fill} over the map")


def test_text_is_as_wide_in_the_png_as_the_layout_measures():
    from io import BytesIO

    from PIL import Image

    for text, bold in (("beverages_section", False), ("Recording 2: a branch at step 3", True)):
        scene = Scene(width=420, height=40, items=[Text(10, 28, text, size=2, bold=bold)])
        columns = Image.open(BytesIO(scene_to_png(scene))).convert("L").point(lambda v: 255 if v < 160 else 0)
        x0, _, x1, _ = columns.getbbox()
        assert abs((x1 - x0) - text_width(text, 2, bold)) <= 3
        (el,) = ET.fromstring(scene_to_svg(scene)).iter(f"{SVG}text")
        assert float(el.get("textLength")) == pytest.approx(text_width(text, 2, bold), abs=0.01)


def test_characters_the_font_lacks_are_replaced():
    from tabula.picture.text import printable

    assert printable("a → b — c") == "a -> b - c"
    assert printable("café “ok”") == "cafe “ok”"
    assert printable("水") == "?"


def test_the_font_draws_every_character_kept():
    """Each character :func:`printable` keeps has a glyph (is not drawn as the font's missing-glyph box)."""
    from PIL import Image, ImageDraw

    from tabula.picture.text import SUPPORTED, font

    face = font(1)

    def ink(ch: str) -> bytes:
        image = Image.new("L", (80, 80), 0)
        ImageDraw.Draw(image).text((10, 10), ch, font=face, fill=255)
        return image.tobytes()

    missing = ink("\ue000")
    assert [ch for ch in sorted(SUPPORTED) if ch != " " and ink(ch) == missing] == []


def test_label_placer_keeps_clear_of_lines_and_inside_its_area():
    from shapely.geometry import LineString

    from tabula.picture.labels import Box, LabelPlacer

    line = LineString([(0, 50), (200, 50)])
    placer = LabelPlacer(Box(0, 0, 200, 100), line.buffer(3))
    first = placer.place(60, 20, (100, 50))
    assert not first.geometry().intersects(line.buffer(3)) and abs(first.cy - 50) <= 25
    second = placer.place(60, 20, (100, 50))
    assert not second.overlaps(first) and not second.geometry().intersects(line.buffer(3))
    edge = placer.place(60, 20, (195, 5))
    assert edge.x1 <= 200 and edge.y0 >= 0, "a label near the edge is moved inside"
    huge = placer.place(500, 20, (100, 90))
    assert huge.x0 == 0 and huge.y1 <= 100, "no clear place: clamped inside the area"


def test_picture_layer_does_not_reach_up():
    """tabula.picture may import model, sketch, synthesis results and program, never session, verify or commands."""
    import ast

    for path in sorted((REPO / "tabula" / "picture").glob("*.py")) + [REPO / "tabula" / "sketch" / "maps.py"]:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for name in names:
                assert not name.startswith(("tabula.session", "tabula.verify", "tabula.commands", "tabula.cli",
                                            "tabula.feedback", "tabula.bench")), f"{path.name} imports {name}"
                if path.name == "maps.py":
                    assert not name.startswith("tabula.picture"), "the sketch layer does not import pictures"


def test_halos_are_drawn_behind_their_labels_and_the_font_is_embedded(spill_svg):
    children = list(spill_svg)
    labels = find(spill_svg, "text", "region-label")
    for label in labels:
        behind = children[children.index(label) - 1]
        assert classes(behind) == {"halo"} and behind.text == label.text and behind.get("x") == label.get("x")
        assert behind.get("stroke") == behind.get("fill") == "#ffffff"
    (style,) = spill_svg.iter(f"{SVG}style")
    assert "@font-face" in style.text and "font/ttf;base64," in style.text


def test_a_label_too_wide_for_its_region_goes_onto_open_floor():
    from shapely.geometry import box

    from tabula.picture.labels import Box, LabelPlacer

    region, other = box(80, 40, 120, 60), box(0, 0, 200, 30)
    placer = LabelPlacer(Box(0, 0, 200, 100))
    placed = placer.place(80, 16, (100, 50), within=region, floor=region.union(other))
    assert not placed.geometry().intersects(region.union(other)), "crosses no region's outline"
    assert abs(placed.cy - 50) <= 30, "and stays near its region"
    centred = LabelPlacer(Box(0, 0, 200, 100)).place(80, 16, (100, 50), within=region)
    assert region.contains(centred.geometry().centroid), "without a floor it is centred in its region"
