"""render()["color"] is the bytes `phong render` writes, for scene files, a bare mesh, and a scene built in numpy."""
import subprocess

import numpy as np
import pytest

import phong
from conftest import REPO, SHARED_DATA, quad, read_png_rgb

SCENES = [REPO / "scenes" / "demo.json", REPO / "scenes" / "course" / "shading.json",
          REPO / "scenes" / "course" / "phong-vs-blinn.json", REPO / "scenes" / "course" / "attenuation.json"]


def cli_png(cli, tmp_path, source):
    out = tmp_path / "cli.png"
    subprocess.run([cli, "render", str(source), "-o", str(out)], check=True, capture_output=True)
    return read_png_rgb(out)


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_scene_file_color_equals_cli_png(cli, tmp_path, path):
    color = phong.Renderer().render(phong.load(str(path)))["color"]
    assert color.dtype == np.uint8 and color.shape[2] == 3
    assert np.array_equal(color, cli_png(cli, tmp_path, path))


def test_bunny_mesh_color_equals_cli_png(cli, tmp_path, bunny):
    assert np.array_equal(phong.Renderer().render(phong.load(bunny))["color"], cli_png(cli, tmp_path, bunny))


# Every reader and a file of several materials (parts): OBJ+MTL, binary PLY, binary STL, glTF (Assimp).
MESHES = ["01_tiny/cube_tinyobj/cube.obj", "01_tiny/cube_binary.ply", "02_small/Spider_binary.stl",
          "01_tiny/BoxTextured.glb", "02_small/suzanne.obj"]


@pytest.mark.parametrize("name", MESHES)
def test_mesh_files_color_equals_cli_png(cli, tmp_path, name):
    path = SHARED_DATA / "meshes" / name
    if not path.exists():
        pytest.skip(f"test data absent: {path}")
    assert np.array_equal(phong.Renderer().render(phong.load(str(path)))["color"], cli_png(cli, tmp_path, path))


def test_numpy_scene_equals_cli_of_its_saved_file(cli, tmp_path):
    # A scene built in Python, saved with its mesh as an OBJ the CLI reads: the same pixels.
    v, f = quad((0.0, 0.0, 0.0), 1.0)
    obj = tmp_path / "quad.obj"
    obj.write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v) +
                   "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f))
    scene = phong.load(str(obj))
    scene.image = phong.Image(width=97, height=61, background=(0.1, 0.2, 0.3))
    scene.camera = phong.Camera.look_at(eye=(0.3, 0.4, 3), fovy=40)
    scene.materials["red"] = phong.Material(diffuse=(0.8, 0.1, 0.1), specular=(0.5, 0.5, 0.5), shininess=32)
    scene.objects[0].material = "red"
    scene.lights = [phong.PointLight(position=(2, 3, 4), quadratic_attenuation=0.02)]
    path = tmp_path / "scene.json"
    scene.save(str(path))
    assert np.array_equal(phong.Renderer().render(scene)["color"], cli_png(cli, tmp_path, path))


def test_render_into_writes_the_same_bytes_into_the_callers_array():
    scene = phong.load(str(SCENES[0]))
    r = phong.Renderer()
    expected = r.render(scene)["color"]
    buf = np.zeros_like(expected)
    r.render_into(scene, color=buf)
    assert np.array_equal(buf, expected)


def test_camera_moves_between_frames_like_new_renderers():
    # The Renderer re-prepares only the camera when only the camera changed: same bytes as a fresh one.
    scene = phong.load(str(SCENES[0]))
    r = phong.Renderer()
    for x in (0.0, 1.5, -2.0):
        scene.camera = phong.Camera.look_at(eye=(x, 1, 6))
        assert np.array_equal(r.render(scene)["color"], phong.Renderer().render(scene)["color"])
