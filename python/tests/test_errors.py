"""Bad input raises phong.Error (a ValueError) or phong.FileError (also an OSError) with the CLI's message."""
import subprocess

import numpy as np
import pytest

import phong
from conftest import quad


def cli_message(cli, path):
    r = subprocess.run([cli, "render", str(path), "-o", "/dev/null"], capture_output=True, text=True)
    assert r.returncode != 0
    return r.stderr


def test_hierarchy():
    assert issubclass(phong.Error, ValueError)
    assert issubclass(phong.FileError, phong.Error) and issubclass(phong.FileError, OSError)


def test_missing_file(tmp_path, cli):
    with pytest.raises(phong.FileError) as e:
        phong.load(str(tmp_path / "nope.json"))
    assert e.value.code == "file-not-found"
    assert str(e.value) in cli_message(cli, tmp_path / "nope.json")


@pytest.mark.parametrize("text", ['{"image": {"width": 0}}', '{"camera": {"fovy": 200}}', '{"lights": [{"typo": 1}]}',
                                  '{"image": ', '{"objects": [{"mesh": "missing.obj"}]}',
                                  '{"camera": {"intrinsics": {"fx": -1, "fy": 1, "cx": 0, "cy": 0}}}'])
def test_bad_scene_files_get_the_cli_message(tmp_path, cli, text):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(phong.Error) as e:
        phong.load(str(path))
    assert str(e.value) in cli_message(cli, path)
    assert e.value.file == str(path) and e.value.message in str(e.value)


def test_malformed_mesh_file(tmp_path, cli):
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(phong.Error) as e:
        phong.load(str(path))
    assert str(e.value) in cli_message(cli, path)


def test_from_json_syntax():
    with pytest.raises(phong.Error, match="1:"):
        phong.Scene.from_json("{,}")


@pytest.mark.parametrize("kwargs, where", [
    (dict(vertices=np.zeros((3, 2)), faces=np.zeros((1, 3), np.int32)), "vertices"),
    (dict(vertices=np.zeros((3, 3), np.int32), faces=np.zeros((1, 3), np.int32)), "vertices"),
    (dict(vertices=np.zeros((3, 3)), faces=np.zeros((1, 3), np.float32)), "faces"),
    (dict(vertices=np.array([[0, 0, 0], [1, 0, 0], [np.nan, 1, 0]]), faces=np.array([[0, 1, 2]])), "vertices[2]"),
    (dict(vertices=np.eye(3), faces=np.array([[0, 1, 3]])), "faces[0]"),
    (dict(vertices=np.eye(3), faces=np.array([[0, 1, -1]])), "faces[0]"),
    (dict(vertices=np.eye(3), faces=np.array([[0, 1, 2]]), normals=np.zeros((3, 3))), "normals[0]"),
    (dict(vertices=np.eye(3), faces=np.array([[0, 1, 2]]), normals=np.ones((2, 3))), "normals"),
    (dict(vertices="abc", faces=np.array([[0, 1, 2]])), "vertices"),
])
def test_bad_arrays(kwargs, where):
    with pytest.raises(phong.Error) as e:
        phong.Mesh(**kwargs)
    assert e.value.where == where


def simple_scene(**kwargs):
    v, f = quad((0, 0, 0), 1.0)
    return phong.Scene(objects=[phong.Object(phong.Mesh(v, f))], **kwargs)


@pytest.mark.parametrize("edit, where", [
    (lambda s: setattr(s.image, "width", 0), "image.width"),
    (lambda s: setattr(s.image, "height", 10**9), "image.height"),
    (lambda s: setattr(s, "camera", phong.Camera(fovy=180)), "camera.fovy"),
    (lambda s: setattr(s, "camera", phong.Camera(near=5, far=1)), "camera.near"),
    (lambda s: setattr(s, "shading", "smooth"), "shading"),
    (lambda s: setattr(s, "lights", [phong.SpotLight(spot_cutoff=120)]), "lights[0].spotCutoff"),
    (lambda s: setattr(s, "lights", [phong.PointLight(diffuse=(1, float("nan"), 1))]), "lights[0].diffuse[1]"),
    (lambda s: setattr(s.objects[0], "material", "gold"), "objects[0].material"),
    (lambda s: setattr(s.objects[0], "transform", np.zeros((4, 4))), "objects[0].transform"),
    (lambda s: setattr(s.objects[0], "transform", np.eye(3)), "objects[0].transform"),
    (lambda s: setattr(s.objects[0], "mesh", "bunny.obj"), "objects[0].mesh"),
    (lambda s: setattr(s, "camera", phong.Camera.from_intrinsics(np.eye(3), 10, 10)), "camera"),
])
def test_bad_scene_values(edit, where):
    scene = simple_scene()
    edit(scene)
    with pytest.raises(phong.Error) as e:
        phong.Renderer().render(scene)
    assert e.value.where == where, str(e.value)


def test_bad_renderer_options():
    with pytest.raises(phong.Error, match="threads"):
        phong.Renderer(threads=-1)
    with pytest.raises(phong.Error, match="unknown rasterizer 'fast'"):
        phong.Renderer(rasterizer="fast")


def test_unknown_aov_and_bad_buffer():
    scene = simple_scene()
    with pytest.raises(phong.Error, match="unknown AOV 'base_color'"):
        phong.Renderer().render(scene, aovs=("color", "base_color"))
    with pytest.raises(phong.Error):
        phong.Renderer().render_into(scene, color=np.zeros((480, 640, 3), np.float32))
    with pytest.raises(phong.Error):
        phong.Renderer().render_into(scene, color=np.zeros((48, 64, 3), np.uint8))


def test_a_renderer_keeps_working_after_an_error():
    scene = simple_scene()
    r = phong.Renderer()
    good = r.render(scene)["color"]
    scene.camera = phong.Camera(fovy=-1)
    with pytest.raises(phong.Error):
        r.render(scene)
    scene.camera = None
    assert np.array_equal(r.render(scene)["color"], good)


def test_bad_intrinsics():
    with pytest.raises(phong.Error) as e:
        phong.Camera.from_intrinsics(np.eye(4), 10, 10)
    assert e.value.where == "camera.K" and e.value.code == "invalid-value"
    with pytest.raises(phong.Error, match="no skew"):
        phong.Camera.from_intrinsics([[100, 1, 5], [0, 100, 5], [0, 0, 1]], 10, 10)


def test_explain_out_of_image():
    with pytest.raises(phong.Error):
        phong.explain(simple_scene(), x=10_000, y=0)
