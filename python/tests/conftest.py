"""Shared helpers of the Python suite: meshes built in numpy, the built CLI, a PNG reader, test data."""
import os
import pathlib
import struct
import zlib

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SHARED_DATA = pathlib.Path(os.environ.get("PHONG_SHARED_DATA", REPO.parent / "shared" / "data"))
BUNNY = SHARED_DATA / "meshes" / "03_medium" / "stanford-bunny.obj"


def quad(center, half, normal_axis=2):
    """Two triangles of a square of half-size `half` centred at `center`, perpendicular to the axis
    `normal_axis`, facing +axis (counter-clockwise seen from +axis)."""
    a, b = [(1, 2), (2, 0), (0, 1)][normal_axis]
    corners = []
    for s, t in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        p = np.array(center, dtype=np.float64)
        p[a] += s * half
        p[b] += t * half
        corners.append(p)
    return np.array(corners), np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)


def merge(*meshes):
    """One (V, F) of several."""
    vs, fs, base = [], [], 0
    for v, f in meshes:
        vs.append(v)
        fs.append(f + base)
        base += len(v)
    return np.concatenate(vs), np.concatenate(fs)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("PHONG_CLI") or str(REPO / "build" / "phong")
    if not os.path.exists(path):
        pytest.skip(f"the phong command line is not built ({path}); set PHONG_CLI")
    return path


@pytest.fixture(scope="session")
def bunny():
    if not BUNNY.exists():
        pytest.skip(f"test data absent: {BUNNY} (../shared/data, see its README)")
    return str(BUNNY)


def read_png_rgb(path):
    """An 8-bit RGB or RGBA, non-interlaced PNG as an (H, W, 3) uint8 array (what phong writes)."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, dtype=np.int32)
        if kind in (0, 2):  # none, up: no dependency within the row
            cur = (line + (prev if kind == 2 else 0)) & 255
        else:
            for x in range(stride):
                a = cur[x - channels] if x >= channels else 0
                b = prev[x]
                c = prev[x - channels] if x >= channels else 0
                if kind == 1:
                    pred = a
                elif kind == 3:
                    pred = (a + b) // 2
                else:  # Paeth
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (line[x] + pred) & 255
        out[y] = cur
        prev = cur
    return out.reshape(height, width, channels)[:, :, :3]


def write_png(path, pixels):
    """An (H, W, 3) or (H, W, 4) uint8 array as an 8-bit RGB or RGBA PNG, by hand (no PIL in Debian's
    interpreter here): rows with filter type 0 (none), one zlib stream, CRCs from zlib."""
    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    height, width, channels = pixels.shape
    raw = b"".join(b"\x00" + pixels[y].tobytes() for y in range(height))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 6 if channels == 4 else 2, 0, 0, 0)
    pathlib.Path(path).write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw))
                                   + chunk(b"IEND", b""))


def noise_image(height, width, channels, seed):
    """Random bytes: every texel differs from its neighbours, so a texel read from the wrong place shows."""
    return np.random.default_rng(seed).integers(0, 256, (height, width, channels), dtype=np.uint8)
