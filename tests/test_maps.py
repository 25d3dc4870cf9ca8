"""ROS occupancy-grid maps: PGM (P5, P2) and YAML loading, coordinates, occupancy, PNG encoding (via Pillow)."""

from __future__ import annotations

import os
import struct
import zlib
from pathlib import Path

import pytest
from conftest import REPO
from shapely.geometry import box

from tabula.model.case import MapRef
from tabula.sketch.maps import (
    MapError, OccupancyMap, encode_png, load_map, map_from_ref, parse_map_yaml, read_pgm, write_bytes_atomic,
)

FREE, WALL, UNKNOWN = 254, 0, 205

YAML = """image: tiny.pgm
resolution: 0.5
origin: [-1.0, -2.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
"""


def write_p5(path: Path, width: int, height: int, values: list[int], maxval: int = 255, comment: bool = True) -> Path:
    header = f"P5\n{'# CREATOR: test' + chr(10) if comment else ''}{width} {height}\n{maxval}\n".encode()
    if maxval < 256:
        body = bytes(values)
    else:
        body = struct.pack(f">{len(values)}H", *values)
    path.write_bytes(header + body)
    return path


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    """A 4x2 map: top row free, wall, unknown, free; bottom row all free. 0.5 m pixels, origin (-1, -2)."""
    write_p5(tmp_path / "tiny.pgm", 4, 2, [FREE, WALL, UNKNOWN, FREE] + [FREE] * 4)
    (tmp_path / "tiny.yaml").write_text(YAML, encoding="utf-8")
    return tmp_path / "tiny.yaml"


# ---------------------------------------------------------------- PGM


def test_p5_with_header_comment(tmp_path):
    path = write_p5(tmp_path / "m.pgm", 3, 2, [0, 100, 255, 1, 2, 3])
    assert read_pgm(path) == (3, 2, bytes([0, 100, 255, 1, 2, 3]))


def test_p5_pixel_values_may_include_whitespace_bytes(tmp_path):
    # 10 and 32 are newline and space: the single byte after maxval ends the header, the rest is pixels
    path = write_p5(tmp_path / "m.pgm", 2, 1, [10, 32], comment=False)
    assert read_pgm(path)[2] == bytes([10, 32])


def test_p5_sixteen_bit_is_scaled_to_eight(tmp_path):
    path = write_p5(tmp_path / "m.pgm", 2, 1, [0, 65535], maxval=65535)
    assert read_pgm(path)[2] == bytes([0, 255])


def test_p2_plain_with_comments_and_small_maxval(tmp_path):
    path = tmp_path / "m.pgm"
    path.write_text("P2\n# a comment\n3 1\n15\n0 15 # trailing comment\n 5\n", encoding="ascii")
    assert read_pgm(path) == (3, 1, bytes([0, 255, 85]))


@pytest.mark.parametrize("content, message", [
    (b"P6\n1 1\n255\n\x00\x00\x00", "not a PGM"),
    (b"P5\n2 2\n255\n\x00\x00\x00", "truncated PGM: 3 of 4"),
    (b"P5\nwide 2\n255\n", "malformed PGM header"),
    (b"P5\n0 2\n255\n", "bad PGM header"),
    (b"P2\n2 1\n255\n1 x", "whole numbers"),
    (b"P2\n2 1\n10\n1 11", "exceeds the maximum value 10"),
])
def test_bad_pgm_is_a_map_error(tmp_path, content, message):
    path = tmp_path / "bad.pgm"
    path.write_bytes(content)
    with pytest.raises(MapError) as err:
        read_pgm(path)
    assert err.value.field == "map.image" and err.value.value == str(path)
    assert message in err.value.message


def test_missing_image_names_the_file(tmp_path):
    with pytest.raises(MapError) as err:
        read_pgm(tmp_path / "nowhere.pgm")
    assert err.value.value == str(tmp_path / "nowhere.pgm") and "no such map image" in err.value.message


# ---------------------------------------------------------------- YAML


def test_yaml_subset():
    data = parse_map_yaml('image: "my map.pgm"  # the image\nresolution: 0.05\norigin: [-1, 2.5, 0.0]\nnegate: 0\n\n# end\n')
    assert data == {"image": "my map.pgm", "resolution": 0.05, "origin": [-1, 2.5, 0.0], "negate": 0}


@pytest.mark.parametrize("text, value", [("resolution 0.05\n", "resolution 0.05"), ("origin: [1, 2\n", "[1, 2"),
                                         ("  nested: 1\n", "nested: 1")])
def test_yaml_outside_the_subset_is_an_error_naming_the_line(text, value):
    with pytest.raises(MapError) as err:
        parse_map_yaml("image: a.pgm\n" + text, "m.yaml")
    assert err.value.field == "m.yaml:2" and err.value.value == value


# ---------------------------------------------------------------- loading and coordinates


def test_load_map_reads_geometry_and_thresholds(tiny):
    m = load_map(tiny)
    assert (m.width, m.height, m.resolution, m.origin) == (4, 2, 0.5, (-1.0, -2.0, 0.0))
    assert m.bounds == (-1.0, -2.0, 1.0, -1.0)
    assert m.image == str(tiny.parent / "tiny.pgm")


def test_row_zero_is_the_top_of_the_map(tiny):
    m = load_map(tiny)
    # the wall pixel is column 1 of the *top* row: map x in [-0.5, 0), y in [-1.5, -1.0)
    assert m.world_to_pixel(-0.25, -1.25) == (1, 0)
    assert m.occupancy(*m.world_to_pixel(-0.25, -1.25)) == "occupied"
    assert m.occupancy(*m.world_to_pixel(-0.25, -1.75)) == "free"  # the bottom row
    assert m.pixel_center(1, 0) == (-0.25, -1.25)
    assert m.pixel_center(0, 1) == (-0.75, -1.75)


def test_trinary_occupancy(tiny):
    m = load_map(tiny)
    assert [m.occupancy(c, 0) for c in range(4)] == ["free", "occupied", "unknown", "free"]
    assert m.grid().tolist() == [[0, 2, 1, 0], [0, 0, 0, 0]]


def test_negate_flips_occupancy(tiny):
    tiny.write_text(YAML.replace("negate: 0", "negate: 1"), encoding="utf-8")
    m = load_map(tiny)
    assert m.occupancy(0, 0) == "occupied" and m.occupancy(1, 0) == "free"


def test_free_fraction_and_known_bounds(tiny):
    m = load_map(tiny)
    assert m.free_fraction(box(-1.0, -2.0, 1.0, -1.0)) == pytest.approx(6 / 8)
    assert m.free_fraction(box(-0.5, -1.5, 0.0, -1.0)) == 0.0  # the wall pixel alone
    assert m.known_bounds() == (-1.0, -2.0, 1.0, -1.0)


@pytest.mark.parametrize("line, field, message", [
    ("resolution: 0.5", "tiny.yaml.resolution", "must be a number"),
    ("origin: [-1.0, -2.0, 0.0]", "tiny.yaml.origin", "list [x, y, yaw]"),
])
def test_bad_yaml_values(tiny, line, field, message):
    bad = {"resolution: 0.5": "resolution: fine", "origin: [-1.0, -2.0, 0.0]": "origin: [1, 2]"}[line]
    tiny.write_text(YAML.replace(line, bad), encoding="utf-8")
    with pytest.raises(MapError) as err:
        load_map(tiny)
    assert err.value.field == field and message in err.value.message


def test_rotated_maps_are_refused(tiny):
    tiny.write_text(YAML.replace("[-1.0, -2.0, 0.0]", "[-1.0, -2.0, 0.5]"), encoding="utf-8")
    with pytest.raises(MapError, match="rotated maps"):
        load_map(tiny)


def test_map_from_a_case_reference_is_relative_to_the_case(tiny):
    m = map_from_ref(MapRef(image="tiny.pgm", resolution=0.25, origin=(0.0, 0.0, 0.0)), tiny.parent)
    assert m.bounds == (0.0, 0.0, 1.0, 0.5)
    with pytest.raises(MapError, match="no such map image"):
        map_from_ref(MapRef(image="tiny.pgm", resolution=0.25), tiny.parent / "elsewhere")


def test_pixel_count_must_match_the_size():
    with pytest.raises(MapError, match="3 pixel values for a 2x2 image"):
        OccupancyMap(width=2, height=2, pixels=bytes(3), resolution=1.0)


@pytest.mark.parametrize("name, size, bounds", [
    ("store", (608, 384), (-10.0, -10.0, 20.4, 9.2)),
    ("map_small", (1024, 1024), (-51.224998, -51.224998, -0.024998, -0.024998)),
])
def test_the_shipped_maps_load(name, size, bounds):
    m = load_map(REPO / "examples" / "maps" / f"{name}.yaml")
    assert (m.width, m.height) == size
    assert m.bounds == pytest.approx(bounds)
    assert 0.05 < (m.grid() == 0).mean() < 0.9, "a real map has free space and other space"


@pytest.mark.parametrize("name", ["store.pgm", "store.yaml", "map_small.pgm", "map_small.yaml"])
def test_shipped_maps_are_the_reference_maps(name):
    reference = REPO.parent / "shared" / "reference" / "maps" / name  # the maps are not copied into tests/reference
    if not reference.is_file():
        pytest.skip("reference maps not found")
    assert (REPO / "examples" / "maps" / name).read_bytes() == reference.read_bytes()


# ---------------------------------------------------------------- PNG


def decode_png(data: bytes) -> tuple[dict, list[bytes]]:
    """A PNG reader for tests: chunks and CRCs checked here, pixels decoded by Pillow (one byte per sample)."""
    from io import BytesIO

    from PIL import Image

    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks = 8, []
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length : pos + 12 + length])
        assert crc == zlib.crc32(kind + body) & 0xFFFFFFFF, f"bad CRC in {kind!r}"
        chunks.append((kind, body))
        pos += 12 + length
    assert chunks[0][0] == b"IHDR" and chunks[-1][0] == b"IEND"
    w, h, depth, colour, *_ = struct.unpack(">IIBBBBB", chunks[0][1])
    image = Image.open(BytesIO(data), formats=["PNG"])
    assert image.size == (w, h) and image.mode == {0: "L", 2: "RGB", 3: "P", 6: "RGBA"}[colour]
    pixels = image.tobytes()
    stride = len(pixels) // h
    rows = [pixels[i * stride : (i + 1) * stride] for i in range(h)]
    header = {"width": w, "height": h, "depth": depth, "colour": colour,
              "palette": next((b for k, b in chunks if k == b"PLTE"), None)}
    return header, rows


def test_png_round_trip_grey_rgb_and_palette():
    header, rows = decode_png(encode_png(2, 2, [b"\x00\x80", b"\xff\x10"]))
    assert (header["width"], header["height"], header["colour"]) == (2, 2, 0) and rows == [b"\x00\x80", b"\xff\x10"]
    header, rows = decode_png(encode_png(1, 1, [b"\x01\x02\x03"], channels=3))
    assert header["colour"] == 2 and rows == [b"\x01\x02\x03"]
    header, rows = decode_png(encode_png(2, 1, [b"\x00\x01"], palette=b"\xff\x00\x00\x00\xff\x00"))
    assert header["colour"] == 3 and header["palette"] == b"\xff\x00\x00\x00\xff\x00"


def test_png_rejects_rows_of_the_wrong_size():
    with pytest.raises(ValueError, match="expected 3"):
        encode_png(3, 1, [b"\x00\x00"])


def test_map_png_crops_and_uses_the_display_palette(tiny):
    header, rows = decode_png(load_map(tiny).to_png((1, 0, 3, 1)))
    assert (header["width"], header["height"]) == (2, 1)
    assert rows == [bytes([2, 1])]  # occupied, unknown


def test_atomic_write_leaves_only_the_target(tmp_path):
    target = tmp_path / "out.png"
    write_bytes_atomic(b"abc", target)
    assert target.read_bytes() == b"abc"
    assert os.listdir(tmp_path) == ["out.png"]
    assert target.stat().st_mode & 0o777 == 0o644


def test_a_header_declaring_a_huge_image_fails_before_decoding(tmp_path):
    path = tmp_path / "huge.pgm"
    path.write_bytes(b"P5\n60000 60000\n255\n\x00\x00")
    with pytest.raises(MapError, match="map image too large: 60000x60000 pixels"):
        read_pgm(path)
    path.write_bytes(b"P2\n4000 4000\n255\n1 2 3\n")  # within the pixel limit, but the file cannot hold it
    with pytest.raises(MapError, match="truncated PGM: 3 of 16000000 pixels"):
        read_pgm(path)


def test_p2_negative_values_are_refused(tmp_path):
    path = tmp_path / "m.pgm"
    path.write_text("P2\n2 1\n255\n-1 3\n", encoding="ascii")
    with pytest.raises(MapError, match="whole numbers"):
        read_pgm(path)


def test_p5_with_a_small_maxval_is_scaled(tmp_path):
    path = write_p5(tmp_path / "m.pgm", 3, 1, [0, 3, 7], maxval=7)
    assert read_pgm(path)[2] == bytes([0, round(3 * 255 / 7), 255])
