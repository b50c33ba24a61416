"""Shared helpers of the Python suite: meshes built in numpy, the built CLI, a PNG reader, test data."""
import os
import pathlib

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
    """An 8-bit RGB or RGBA, non-interlaced PNG as an (H, W, 3) uint8 array (what phong writes), decoded by
    Pillow (Debian's python3-pil): a decoder that is not phong's."""
    from PIL import Image
    with Image.open(path) as image:
        assert image.format == "PNG" and image.mode in ("RGB", "RGBA"), (image.format, image.mode)
        return np.asarray(image)[:, :, :3].copy()


def write_png(path, pixels):
    """An (H, W, 3) or (H, W, 4) uint8 array as an 8-bit RGB or RGBA PNG, written by Pillow."""
    from PIL import Image
    Image.fromarray(np.ascontiguousarray(pixels, dtype=np.uint8)).save(path)


def noise_image(height, width, channels, seed):
    """Random bytes: every texel differs from its neighbours, so a texel read from the wrong place shows."""
    return np.random.default_rng(seed).integers(0, 256, (height, width, channels), dtype=np.uint8)
