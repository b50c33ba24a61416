"""The lighting models from Python: the library's list, Material.parameters checked as a scene file's keys,
and scenes carrying them through the scene file form and back."""
import json

import numpy as np
import pytest

import phong
from conftest import quad


def scene_with(lighting, parameters):
    V, F = quad((0, 0, 0), 1.0)
    mesh = phong.Mesh(vertices=V.astype(np.float32), faces=F.astype(np.uint32))
    return phong.Scene(
        image=phong.Image(width=40, height=30),
        camera=phong.Camera.look_at(eye=(0.4, 0.3, 2.5)),
        lights=[phong.PointLight(position=(1, 1, 2))],
        materials={"m": phong.Material(diffuse=(0.7, 0.5, 0.3), specular=(0.6, 0.6, 0.6), shininess=16,
                                       parameters=dict(parameters))},
        objects=[phong.Object(mesh, material="m")], lighting=lighting)


SCENE_FILE = """{"image": {"width": 40, "height": 30},
  "camera": {"position": [0.4, 0.3, 2.5], "target": [0, 0, 0]},
  "render": {"lighting": "%s"}, "lights": [{"position": [1, 1, 2]}],
  "materials": {"m": {"diffuse": [0.7, 0.5, 0.3], "specular": [0.6, 0.6, 0.6], "shininess": 16%s}},
  "objects": [{"mesh": {"primitive": "sphere", "segments": 16, "rings": 8}, "material": "m"}]}"""


def test_the_list_is_the_librarys(cli):
    import subprocess
    models = phong.lighting_models()
    names = [m["name"] for m in models]
    assert names[:3] == ["phong", "blinn-phong", "lambert"] and len(set(names)) == len(names)
    # The command line takes the same names (its --lighting check is the library's list too).
    help_text = subprocess.run([cli, "render", "--help"], capture_output=True, text=True).stdout
    assert " | ".join(names) in help_text
    by_name = {m["name"]: m for m in models}
    ct = by_name["cook-torrance"]
    assert [p["name"] for p in ct["parameters"]] == ["roughness", "f0"]
    assert {"D", "F", "G"} <= {q["name"] for q in ct["quantities"]}
    for m in models:
        for p in m["parameters"]:
            assert p["min"] <= p["default"] <= p["max"] and p["meaning"]


def test_every_model_renders_and_python_parameters_are_the_scene_files():
    renderer = phong.Renderer(threads=1)
    images = {}
    for model in phong.lighting_models():
        # Each parameter a third of the way through its range, set from Python and in a scene file.
        params = {p["name"]: (round if p["integer"] else float)(p["min"] + (p["max"] - p["min"]) / 3)
                  for p in model["parameters"]}
        keys = "".join(', "%s": %s' % (k, json.dumps(v)) for k, v in params.items())
        from_file = phong.Scene.from_json(SCENE_FILE % (model["name"], keys))
        assert from_file.materials["m"].parameters == pytest.approx(params)
        built = from_file.copy()
        built.materials["m"] = phong.Material(diffuse=(0.7, 0.5, 0.3), specular=(0.6, 0.6, 0.6), shininess=16,
                                              parameters=params)
        a = renderer.render(from_file)["color"]
        assert np.array_equal(renderer.render(built)["color"], a), model["name"]
        images[model["name"]] = a
        if model["parameters"]:
            # The parameters matter: the defaults draw another image.
            built.materials["m"].parameters = {}
            assert not np.array_equal(renderer.render(built)["color"], a), model["name"]
    assert len({img.tobytes() for img in images.values()}) == len(images)


def test_round_trip_keeps_the_parameters(tmp_path):
    # A scene file's scene, its material's parameters set from Python, to the file form and back.
    scene = phong.Scene.from_json(SCENE_FILE % ("phong", ""), str(tmp_path / "s.json"))
    scene.lighting = "cook-torrance"
    scene.materials["m"].parameters.update({"roughness": 0.2, "f0": 0.5})
    scene.materials["m"].parameters["sigma"] = 0.75  # read by another model: kept as well
    text = scene.to_json(str(tmp_path / "s.json"))
    j = json.loads(text)
    assert j["render"]["lighting"] == "cook-torrance"
    assert j["materials"]["m"]["roughness"] == pytest.approx(0.2) and j["materials"]["m"]["f0"] == pytest.approx(0.5)
    assert j["materials"]["m"]["sigma"] == pytest.approx(0.75)
    again = phong.Scene.from_json(text, str(tmp_path / "s.json"))
    assert again.lighting == "cook-torrance"
    assert again.materials["m"].parameters == pytest.approx({"roughness": 0.2, "f0": 0.5, "sigma": 0.75})
    assert json.loads(again.to_json(str(tmp_path / "s.json"))) == j
    r = phong.Renderer(threads=1)
    assert np.array_equal(r.render(again)["color"], r.render(scene)["color"])


def test_copy_has_its_own_parameters():
    scene = scene_with("oren-nayar", {"sigma": 0.3})
    other = scene.copy()
    other.materials["m"].parameters["sigma"] = 1.0
    assert scene.materials["m"].parameters == {"sigma": 0.3}


@pytest.mark.parametrize("parameters, where, message", [
    ({"roughnes": 0.2}, "materials['m'].parameters['roughnes']", "no lighting model reads 'roughnes'"),
    ({"roughness": 2}, "materials['m'].parameters['roughness']", "must be in [0.001, 1], got 2"),
    ({"toonBands": 2.5}, "materials['m'].parameters['toonBands']", "must be an integer, got 2.5"),
    ({"f0": "high"}, "materials['m'].parameters['f0']", "expected a number, got str"),
])
def test_bad_parameters_name_the_key(parameters, where, message):
    scene = scene_with("cook-torrance", parameters)
    for use in (lambda: phong.Renderer().render(scene), scene.check, scene.to_json):
        with pytest.raises(phong.Error) as e:
            use()
        assert e.value.where == where and message in e.value.message, str(e.value)


def test_explain_reports_the_models_quantities():
    scene = scene_with("cook-torrance", {"roughness": 0.3, "f0": 0.2})
    e = phong.explain(scene, 20, 15)
    assert e["lighting"] == "cook-torrance" and e["material"]["parameters"] == pytest.approx({"roughness": 0.3, "f0": 0.2})
    light = e["lights"][0]
    model = next(m for m in phong.lighting_models() if m["name"] == "cook-torrance")
    assert list(light["model"]) == [q["name"] for q in model["quantities"]]
    assert light["diffuse"] == pytest.approx([light["att"] * light["spot"] * light["diffuseFactor"] * c * d
                                              for c, d in zip(light["Ld"], e["material"]["Md"])], rel=1e-5)
