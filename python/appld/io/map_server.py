"""ROS map_server's map files: a PGM image and a YAML description, as ``map_saver``
writes them and ``map_server`` loads them in its default trinary mode.

Writing follows ``map_saver``: a cell of 0..25 (percent) is free (254), 65..100 occupied
(0), anything else, unknown (255) included, is unknown (205). The image's first row is
the top of the map (the largest y), so rows are flipped against `StaticMap`'s. Reading
follows ``map_server``: a pixel's occupancy probability is (255 - value) / 255 (``negate:
1``: value / 255); above ``occupied_thresh`` it is occupied (100), below ``free_thresh``
free (0), otherwise unknown (255). A trinary map (0, 100, 255) therefore survives a save
and a load unchanged.
"""

from __future__ import annotations

import math
import os
import pathlib

import numpy as np
import yaml

from appld.demonstration import OCCUPIED, UNKNOWN, StaticMap

FREE_PIXEL, OCCUPIED_PIXEL, UNKNOWN_PIXEL = 254, 0, 205
SAVER_FREE, SAVER_OCCUPIED = 25, 65  # map_saver's default thresholds (percent)
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196  # what map_saver writes into the YAML


def save_map_server(static_map: StaticMap, stem) -> tuple[str, str]:
    """Writes `static_map` as ``stem.pgm`` and ``stem.yaml`` (creating the directory) and
    returns their paths."""
    stem = pathlib.Path(os.fspath(stem))
    stem.parent.mkdir(parents=True, exist_ok=True)
    occ = static_map.occupancy
    pixels = np.full(occ.shape, UNKNOWN_PIXEL, np.uint8)
    pixels[occ <= SAVER_FREE] = FREE_PIXEL
    pixels[(occ >= SAVER_OCCUPIED) & (occ <= OCCUPIED)] = OCCUPIED_PIXEL
    height, width = occ.shape
    pgm = stem.with_name(stem.name + ".pgm")
    with open(pgm, "wb") as f:
        f.write(
            f"P5\n# CREATOR: appld {static_map.map_resolution:.3f} m/pix\n{width} {height}\n255\n".encode()
        )
        f.write(np.ascontiguousarray(pixels[::-1]).tobytes())
    description = {
        "image": pgm.name,
        "resolution": float(static_map.map_resolution),
        "origin": [float(static_map.map_origin[0]), float(static_map.map_origin[1]), 0.0],
        "negate": 0,
        "occupied_thresh": OCCUPIED_THRESH,
        "free_thresh": FREE_THRESH,
    }
    path = stem.with_name(stem.name + ".yaml")
    path.write_text(yaml.safe_dump(description, sort_keys=False))
    return str(pgm), str(path)


def _pgm_tokens(data: bytes, count: int, path) -> tuple[list[int], int]:
    """The first `count` whitespace-separated header numbers of a PGM (comments skipped)
    and the offset just past the single whitespace byte that ends the header."""
    tokens, i = [], 0
    while len(tokens) < count:
        while i < len(data) and data[i : i + 1].isspace():
            i += 1
        if data[i : i + 1] == b"#":
            while i < len(data) and data[i : i + 1] not in (b"\n", b"\r"):
                i += 1
            continue
        j = i
        while j < len(data) and not data[j : j + 1].isspace() and data[j : j + 1] != b"#":
            j += 1
        if j == i:
            raise ValueError(f"{path}: truncated PGM header")
        tokens.append(data[i:j])
        i = j
    try:
        numbers = [int(t) for t in tokens]
    except ValueError:
        raise ValueError(f"{path}: PGM header holds a non-number") from None
    return numbers, i + 1


def _read_pgm(path) -> np.ndarray:
    data = pathlib.Path(path).read_bytes()
    if data[:2] != b"P5":
        raise ValueError(f"{path}: not a binary PGM (P5) image; only PGM map images are read")
    (width, height, maxval), offset = _pgm_tokens(data[2:], 3, path)
    if width <= 0 or height <= 0 or not 0 < maxval <= 255:
        raise ValueError(f"{path}: need a positive size and an 8-bit maxval, got {width}x{height}, {maxval}")
    pixels = np.frombuffer(data, np.uint8, count=-1, offset=2 + offset)
    if pixels.size < width * height:
        raise ValueError(f"{path}: {pixels.size} pixels for a {width}x{height} image")
    return pixels[: width * height].reshape(height, width).astype(np.float64) * (255.0 / maxval)


def _number(description: dict, key: str, path) -> float:
    if key not in description:
        raise ValueError(f"{path}: no {key!r}")
    try:
        value = float(description[key])
    except (TypeError, ValueError):
        raise ValueError(f"{path}: {key!r} is not a number: {description[key]!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{path}: {key!r} is not finite")
    return value


def load_map_server(yaml_path) -> StaticMap:
    """The trinary `StaticMap` (0 free, 100 occupied, 255 unknown) of a map_server YAML
    file and the PGM image it names (relative to the YAML's directory)."""
    yaml_path = pathlib.Path(os.fspath(yaml_path))
    description = yaml.safe_load(yaml_path.read_text())
    if not isinstance(description, dict):
        raise ValueError(f"{yaml_path}: not a map_server map description")
    if description.get("mode", "trinary") != "trinary":
        raise ValueError(f"{yaml_path}: only trinary maps are read, not mode {description['mode']!r}")
    if "image" not in description:
        raise ValueError(f"{yaml_path}: no 'image'")
    resolution = _number(description, "resolution", yaml_path)
    occupied_thresh = _number(description, "occupied_thresh", yaml_path)
    free_thresh = _number(description, "free_thresh", yaml_path)
    origin = description.get("origin")
    if not isinstance(origin, list | tuple) or len(origin) != 3:
        raise ValueError(f"{yaml_path}: 'origin' must be [x, y, yaw], got {origin!r}")
    x, y, yaw = (_number({"origin": v}, "origin", yaml_path) for v in origin)
    if yaw != 0.0:
        raise ValueError(f"{yaml_path}: a rotated map origin (yaw {yaw}) is not supported")
    value = _read_pgm(yaml_path.parent / str(description["image"]))[::-1]
    negate = int(description.get("negate", 0))
    p = value / 255.0 if negate else (255.0 - value) / 255.0
    occupancy = np.full(p.shape, UNKNOWN, np.uint8)
    occupancy[p > occupied_thresh] = OCCUPIED
    occupancy[p < free_thresh] = 0
    return StaticMap(occupancy=occupancy, map_resolution=resolution, map_origin=(x, y))
