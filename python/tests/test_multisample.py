"""Multisample anti-aliasing from Python (Scene.samples): coverage at the standard sample positions,
checked against coverage computed here."""
import numpy as np
import pytest

import phong

# The standard patterns (Direct3D 11, Vulkan) as OpenGL places them: offsets from the pixel centre in
# 1/16 pixel, y negated for the image's rows (row 0 on top).
PATTERNS = {
    2: [(4, -4), (-4, 4)],
    4: [(-2, 6), (6, 2), (-6, -2), (2, -6)],
    8: [(1, 3), (-1, -3), (5, -1), (-3, 5), (-5, -5), (-7, 1), (3, -7), (7, 7)],
}
TRIANGLE = np.array([[-0.9, -0.8, 0.0], [0.85, -0.3, 0.0], [-0.2, 0.9, 0.0]], np.float32)


def triangle_scene(n, samples):
    white = phong.Material(ambient=(0, 0, 0), diffuse=(0, 0, 0), specular=(0, 0, 0), emission=(1, 1, 1))
    return phong.Scene(
        image=phong.Image(width=n, height=n, background=(0, 0, 0)),
        camera=phong.Camera(position=(0, 0, 5), target=(0, 0, 0), projection="orthographic", height=2.0),
        lights=[phong.PointLight(diffuse=(0, 0, 0), specular=(0, 0, 0))], global_ambient=(0, 0, 0),
        materials={"white": white},
        objects=[phong.Object(phong.Mesh(TRIANGLE, np.array([[0, 1, 2]], np.uint32)), material="white")],
        samples=samples)


def expected_coverage(n, pattern):
    """Per pixel: the samples inside the triangle, and whether any sample lies within 1/128 pixel of an edge
    (snapping to 1/256 pixel may move it across: not compared)."""
    corners = (TRIANGLE[:, :2] + [1.0, -1.0]) * [n / 2.0, -n / 2.0]  # world to pixels, y down
    ys, xs = np.mgrid[0:n, 0:n].astype(np.float64)
    inside = np.zeros((n, n), int)
    near = np.zeros((n, n), bool)
    for ox, oy in pattern:
        px, py = xs + 0.5 + ox / 16.0, ys + 0.5 + oy / 16.0
        signs = []
        for i in range(3):
            (ax, ay), (bx, by) = corners[i], corners[(i + 1) % 3]
            length = np.hypot(bx - ax, by - ay)
            d = ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) / length  # signed distance in pixels
            signs.append(d)
            near |= np.abs(d) < 1.0 / 128
        d = np.array(signs)
        inside += np.all(d > 0, axis=0) | np.all(d < 0, axis=0)
    return inside, near


@pytest.mark.parametrize("samples", [2, 4, 8])
def test_edges_resolve_to_the_fraction_of_samples_covered(samples):
    n = 48
    image = phong.Renderer().render(triangle_scene(n, samples))["color"]
    inside, near = expected_coverage(n, PATTERNS[samples])
    want = (255 * inside + samples // 2) // samples  # the mean of the samples' bytes, rounded half up
    compared = ~near
    assert compared.sum() > 0.95 * n * n
    partial = compared & (inside > 0) & (inside < samples)
    assert partial.sum() > 40  # the edges are really blended
    for c in range(3):
        assert np.array_equal(image[:, :, c][compared], want[compared])


def test_one_sample_is_the_image_without_multisampling():
    one = phong.Renderer().render(triangle_scene(32, 1))["color"]
    assert set(np.unique(one)) <= {0, 255}
    four = phong.Renderer().render(triangle_scene(32, 4))["color"]
    assert not np.array_equal(one, four)


def test_samples_round_trip_through_the_scene_file():
    assert phong.Scene.from_json('{"render": {"samples": 8}}').samples == 8
    assert phong.Scene.from_json(phong.Scene(samples=16).to_json()).samples == 16


@pytest.mark.parametrize("bad", [0, 3, 32])
def test_a_sample_count_gl_does_not_have_is_an_error(bad):
    with pytest.raises(phong.Error) as e:
        phong.Renderer().render(triangle_scene(8, bad))
    assert "samples" in e.value.where and "1, 2, 4, 8 or 16" in e.value.message
