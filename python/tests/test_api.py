"""The rest of the API: scene files in and out, explain, docstrings, stubs, the issue's example."""
import json
import pathlib

import numpy as np

import phong
from conftest import REPO, quad


def test_the_issue_example_runs():
    V, F = quad((0, 0, 0), 1.0)
    mesh = phong.Mesh(vertices=V.astype(np.float32), faces=F.astype(np.uint32), normals=None)
    scene = phong.Scene(
        image=phong.Image(width=64, height=48, background=(0, 0, 0)),
        camera=phong.Camera.look_at(eye=(0, 0, 3), target=(0, 0, 0), up=(0, 1, 0), fovy=45, near=0.1, far=100),
        lights=[phong.PointLight(position=(2, 3, 4), quadratic_attenuation=0.02),
                phong.DirectionalLight(direction=(0, 0, -1)), phong.SpotLight(position=(0, 0, 3), spot_cutoff=30)],
        materials={"red": phong.Material(diffuse=(0.8, 0.1, 0.1), specular=(0.5, 0.5, 0.5), shininess=32)},
        objects=[phong.Object(mesh, material="red", transform=np.eye(4))],
        shading="phong", lighting="phong")
    out = phong.Renderer(threads=0).render(scene, aovs=("color", "depth", "object_id", "triangle_id", "normal",
                                                        "ambient", "diffuse", "specular", "emission", "coverage"))
    assert out["color"].shape == (48, 64, 3) and out["color"].dtype == np.uint8
    assert out["depth"].shape == (48, 64) and abs(out["depth"][24, 32] - 3) < 1e-5
    assert out["normal"].shape == (48, 64, 3) and out["coverage"][24, 32] == 1
    # The terms add up to the colour before clamping and quantisation.
    total = out["ambient"] + out["diffuse"] + out["specular"] + out["emission"]
    assert np.abs(np.round(np.clip(total, 0, 1) * 255) - out["color"]).max() <= 1
    e = phong.explain(scene, x=32, y=24)
    assert e["object"]["index"] == 0 and e["rgb8Tiled"] == [int(c) for c in out["color"][24, 32]]


def test_json_round_trip(tmp_path):
    scene = phong.load(str(REPO / "scenes" / "demo.json"))
    text = scene.to_json(str(tmp_path / "copy.json"))
    again = phong.Scene.from_json(text, str(tmp_path / "copy.json"))
    assert json.loads(again.to_json(str(tmp_path / "copy.json"))) == json.loads(text)
    scene.save(str(tmp_path / "saved.json"))
    a = phong.Renderer().render(scene)["color"]
    assert np.array_equal(phong.Renderer().render(phong.load(str(tmp_path / "saved.json")))["color"], a)


def test_intrinsics_in_the_scene_file(tmp_path):
    T = [1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 4, 0, 0, 0, 1]
    text = json.dumps({"image": {"width": 80, "height": 60},
                       "camera": {"intrinsics": {"fx": 70, "fy": 72, "cx": 30, "cy": 25}, "worldFromCamera": T,
                                  "convention": "opengl", "near": 0.5, "far": 20},
                       "objects": [{"mesh": {"primitive": "sphere"}}]})
    scene = phong.Scene.from_json(text)
    assert scene.camera.intrinsics == (70, 72, 30, 25) and scene.camera.convention == "opengl"
    assert np.array_equal(scene.camera.world_from_camera, np.array(T, float).reshape(4, 4))
    again = phong.Scene.from_json(scene.to_json())
    assert np.array_equal(phong.Renderer().render(again)["color"], phong.Renderer().render(scene)["color"])


def test_docstrings_and_stubs():
    assert "GIL" in phong.Renderer.__doc__ and "depth" in phong.Renderer.render.__doc__
    assert phong.Mesh.__doc__ and phong.load.__doc__ and phong.Camera.from_intrinsics.__doc__
    stubs = pathlib.Path(phong.__file__).with_name("__init__.pyi")
    assert stubs.exists() and "def render(" in stubs.read_text()


def test_loaded_bunny_has_depth_and_ids(bunny):
    scene = phong.load(bunny)
    out = phong.Renderer().render(scene, aovs=("color", "depth", "object_id", "triangle_id"))
    hit = out["object_id"] == 0
    assert hit.sum() > 1000 and np.isfinite(out["depth"][hit]).all() and np.isinf(out["depth"][~hit]).all()
    assert out["triangle_id"][hit].max() < scene.objects[0].mesh.triangle_count


def test_copy_is_independent():
    scene = phong.load(str(REPO / "scenes" / "demo.json"))
    other = scene.copy()
    other.lights[0].diffuse = (0, 0, 0)
    other.image.width = 10
    assert scene.lights[0].diffuse != (0, 0, 0) and scene.image.width != 10
    assert other.objects[0].mesh is scene.objects[0].mesh
