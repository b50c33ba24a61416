"""Textures from Python: numpy images and image files on meshes with uvs, the albedo and uv outputs, the
errors, and scene files with maps through load, to_json and back.

The reference scene is tests/unit/test_textures.cpp's quadScene: an emissive square (emission 1, its map
ke) exactly filling the image of an orthographic camera, every light black and no global ambient, so each
pixel is ke at its centre: a texture as large as the image is drawn back texel for texel, whatever the
filter (1:1, every filter reads the texel under the pixel centre) and the colour space (decoding a byte
from sRGB and encoding it again gives it back)."""
import copy
import json
import pathlib
import subprocess
import threading

import numpy as np
import pytest

import phong
from conftest import noise_image, read_png_rgb, write_png

# The square [-1, 1]² in z = 0 facing +z, uv (0, 0) at its top-left corner (-1, 1), v down the image.
QUAD_V = np.array([[-1, 1, 0], [-1, -1, 0], [1, -1, 0], [1, 1, 0]], np.float32)
QUAD_F = np.array([[0, 1, 2], [0, 2, 3]], np.int32)
QUAD_UV = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], np.float32)
QUAD_N = np.tile(np.float32([0, 0, 1]), (4, 1))


def quad_scene(n, material, uvs=QUAD_UV, **scene_keys):
    """An n × n image of the square drawn with `material` (its colours are set by the caller)."""
    return phong.Scene(
        image=phong.Image(width=n, height=n),
        camera=phong.Camera(position=(0, 0, 5), target=(0, 0, 0), projection="orthographic", height=2.0),
        lights=[phong.PointLight(diffuse=(0, 0, 0), specular=(0, 0, 0))], global_ambient=(0, 0, 0),
        materials={"textured": material},
        objects=[phong.Object(phong.Mesh(QUAD_V, QUAD_F, normals=QUAD_N, uvs=uvs), material="textured")],
        **scene_keys)


def emissive(emission_map, **keys):
    return phong.Material(ambient=(0, 0, 0), diffuse=(0, 0, 0), specular=(0, 0, 0), emission=(1, 1, 1),
                          emission_map=emission_map, **keys)


# ---- phong.Texture ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("channels", [1, 3, 4])
def test_texture_from_numpy_keeps_its_texels(channels):
    image = noise_image(5, 7, channels, seed=channels)
    t = phong.Texture(image[:, :, 0] if channels == 1 else image, name="noise")
    assert (t.width, t.height, t.name, t.shape) == (7, 5, "noise", (5, 7, 4))
    pixels = t.pixels()
    assert pixels.shape == (5, 7, 4) and pixels.dtype == np.uint8 and not pixels.flags.writeable
    rgb = np.repeat(image, 3, axis=2) if channels == 1 else image[:, :, :3]
    assert np.array_equal(pixels[:, :, :3], rgb)
    assert np.array_equal(pixels[:, :, 3], image[:, :, 3] if channels == 4 else np.full((5, 7), 255))


def test_texture_is_a_copy_of_the_array():
    image = noise_image(4, 4, 3, seed=1)
    t = phong.Texture(image[::-1])  # a non-contiguous view is read as numpy shows it
    image[:] = 0
    assert t.pixels()[:, :, :3].any()
    assert np.array_equal(t.pixels()[0, :, :3], noise_image(4, 4, 3, seed=1)[3])


def test_texture_load_and_identity(tmp_path):
    image = noise_image(6, 9, 4, seed=2)
    path = tmp_path / "noise.png"
    write_png(path, image)
    t = phong.Texture.load(str(path))
    assert t.name == str(path) and np.array_equal(t.pixels(), image)
    assert phong.Texture.load(path) is t  # os.PathLike
    # The same unchanged file, while its texture lives, is the same texture.
    assert phong.Texture.load(str(path)) is t
    assert phong.Texture.load(str(path)) == t and hash(phong.Texture.load(str(path))) == hash(t)
    assert phong.Texture(image) != t  # equal texels, another image
    # A file changed since is read again.
    write_png(path, image[:3])
    again = phong.Texture.load(str(path))
    assert again is not t and again.height == 3 and t.height == 6


# ---- drawn 1:1 ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("rasterizer", ["tiled", "scanline"])
@pytest.mark.parametrize("texture_filter", ["nearest", "bilinear", "trilinear"])
@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_one_to_one_emission_map_reproduces_the_texture(rasterizer, texture_filter, shading):
    n = 24
    image = noise_image(n, n, 3, seed=3)
    scene = quad_scene(n, emissive(phong.Texture(image), texture_filter=texture_filter), shading=shading)
    color = phong.Renderer(rasterizer=rasterizer).render(scene)["color"]
    assert np.array_equal(color, image)


def test_srgb_one_to_one_and_rgba_alpha_ignored():
    n = 16
    image = noise_image(n, n, 4, seed=4)
    scene = quad_scene(n, emissive(phong.Texture(image), texture_filter="nearest"), color_space="srgb")
    assert np.array_equal(phong.Renderer().render(scene)["color"], image[:, :, :3])


def test_wrap_modes_read_texels_outside_the_unit_square():
    # uv from -1 to 2 across the square: three repetitions of an n × n texture on a 3n × 3n image; the pixel
    # x reads u·n = x + 0.5 - n, texel x - n before wrapping (OpenGL's rules, computed here).
    n = 8
    image = noise_image(n, n, 3, seed=5)
    uvs = QUAD_UV * 3 - 1
    index = np.arange(3 * n) - n
    wrapped = {"repeat": index % n, "clamp": np.clip(index, 0, n - 1),
               "mirror": np.where((index // n) % 2 == 0, index % n, n - 1 - index % n)}
    for wrap, i in wrapped.items():
        scene = quad_scene(3 * n, emissive(phong.Texture(image), texture_filter="nearest", texture_wrap=wrap), uvs=uvs)
        assert np.array_equal(phong.Renderer().render(scene)["color"], image[i][:, i]), wrap


# ---- albedo and uv -----------------------------------------------------------------------------------------

def test_uv_and_albedo_outputs():
    n = 20
    image = noise_image(n, n, 3, seed=6)
    Md = np.float32([0.5, 1.0, 0.25])
    material = phong.Material(ambient=(0, 0, 0), diffuse=tuple(Md), diffuse_map=phong.Texture(image),
                              texture_filter="nearest")
    out = phong.Renderer().render(quad_scene(n, material), aovs=("uv", "albedo"))
    uv, albedo = out["uv"], out["albedo"]
    assert uv.shape == albedo.shape == (n, n, 3) and uv.dtype == albedo.dtype == np.float32
    # The pixel centre (x + 0.5, y + 0.5) of a square spanning the image from uv (0, 0) to (1, 1).
    y, x = np.mgrid[0:n, 0:n]
    np.testing.assert_allclose(uv[:, :, 0], (x + 0.5) / n, atol=1e-5)
    np.testing.assert_allclose(uv[:, :, 1], (y + 0.5) / n, atol=1e-5)
    assert not uv[:, :, 2].any()
    np.testing.assert_allclose(albedo, Md * (image / 255.0), atol=1e-6)


def test_albedo_without_maps_is_the_diffuse_colour_and_uv_the_meshs():
    scene = quad_scene(8, phong.Material(diffuse=(0.1, 0.2, 0.3)))
    scene.image = phong.Image(width=12, height=8)  # the square leaves background at both sides
    out = phong.Renderer().render(scene, aovs=("albedo", "uv", "object_id"))
    inside = out["object_id"] == 0
    assert inside.any() and not inside.all()
    np.testing.assert_allclose(out["albedo"][inside], np.tile(np.float32([0.1, 0.2, 0.3]), (inside.sum(), 1)))
    assert not out["albedo"][~inside].any() and not out["uv"][~inside].any()
    # Without maps the uv AOV still shows the mesh's coordinates: the square's 8 columns from u = 1/16.
    x0 = np.where(inside.any(axis=0))[0][0]
    y, x = np.mgrid[0:8, 0:12]
    np.testing.assert_allclose(out["uv"][:, :, 0][inside], ((x - x0 + 0.5) / 8)[inside], atol=1e-5)
    np.testing.assert_allclose(out["uv"][:, :, 1][inside], ((y + 0.5) / 8)[inside], atol=1e-5)


# ---- errors --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("uvs, where", [
    (np.zeros((4, 3), np.float32), "uvs"),
    (np.zeros((4, 2), np.int32), "uvs"),
    (np.zeros(8, np.float32), "uvs"),
    ("uv", "uvs"),
    (np.zeros((3, 2), np.float32), "uvs"),
    (np.array([[0, 0], [0, np.inf], [1, 1], [1, 0]], np.float64), "uvs[1]"),
])
def test_bad_uvs(uvs, where):
    with pytest.raises(phong.Error) as e:
        phong.Mesh(QUAD_V, QUAD_F, uvs=uvs)
    assert e.value.where == where


@pytest.mark.parametrize("array", [
    np.zeros((4, 4, 3), np.float32), np.zeros((4, 4, 3), np.int32), np.zeros((4, 4, 2), np.uint8),
    np.zeros((4,), np.uint8), np.zeros((4, 4, 3, 1), np.uint8), np.zeros((0, 4, 3), np.uint8),
    np.zeros((1, 16385), np.uint8), "pixels",
])
def test_bad_texture_arrays(array):
    with pytest.raises(phong.Error) as e:
        phong.Texture(array)
    assert e.value.where == "array"


def test_missing_and_bad_image_files(tmp_path):
    with pytest.raises(phong.FileError) as e:
        phong.Texture.load(str(tmp_path / "nope.png"))
    assert e.value.code == "file-not-found"
    (tmp_path / "text.png").write_text("not an image")
    with pytest.raises(phong.Error):
        phong.Texture.load(str(tmp_path / "text.png"))
    # A material's path: the error names the field and the file, resolved.
    scene = quad_scene(4, emissive(str(tmp_path / "nope.png")))
    with pytest.raises(phong.FileError) as e:
        phong.Renderer().render(scene)
    assert e.value.where == "materials['textured'].emission_map" and str(tmp_path / "nope.png") in e.value.message
    scene.materials["textured"].emission_map = "text.png"
    scene.source_path = str(tmp_path / "scene.json")
    with pytest.raises(phong.Error) as e:
        phong.Renderer().render(scene)
    assert e.value.where == "materials['textured'].emission_map" and str(tmp_path / "text.png") in str(e.value)


@pytest.mark.parametrize("edit, where", [
    (lambda m, s: setattr(m, "diffuse_map", 3), "materials['textured'].diffuse_map"),
    (lambda m, s: setattr(m, "diffuse_map", ""), "materials['textured'].diffuse_map"),
    (lambda m, s: setattr(m, "texture_wrap", "wrap"), "materials['textured'].texture_wrap"),
    (lambda m, s: setattr(m, "texture_filter", "linear"), "materials['textured'].texture_filter"),
    (lambda m, s: setattr(s, "color_space", "sRGB"), "color_space"),
])
def test_bad_material_values(edit, where):
    scene = quad_scene(4, emissive(phong.Texture(np.zeros((2, 2, 3), np.uint8))))
    edit(scene.materials["textured"], scene)
    with pytest.raises(phong.Error) as e:
        phong.Renderer().render(scene)
    assert e.value.where == where


def test_a_map_on_a_mesh_without_uvs_names_the_object():
    scene = quad_scene(4, emissive(phong.Texture(np.zeros((2, 2, 3), np.uint8))), uvs=None)
    for aovs in (("color",), ("uv",)):
        with pytest.raises(phong.Error) as e:
            phong.Renderer().render(scene, aovs=aovs)
        assert e.value.where == "objects[0]" and "textured" in e.value.message and "texture coordinates" in str(e.value)


# ---- scene files with maps ---------------------------------------------------------------------------------

def write_quad_obj(folder, image_name):
    """quad.obj with quad.mtl: the square with OBJ's v-up texture coordinates (vt 0 1 at the top-left), its
    material emissive through map_Ke and black otherwise."""
    (folder / "quad.mtl").write_text(f"newmtl glow\nKa 0 0 0\nKd 0 0 0\nKs 0 0 0\nKe 1 1 1\nmap_Ke {image_name}\n")
    (folder / "quad.obj").write_text(
        "mtllib quad.mtl\nv -1 1 0\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nvt 0 1\nvt 0 0\nvt 1 0\nvt 1 1\n"
        "vn 0 0 1\nusemtl glow\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")


def write_scene(folder, n):
    """scene.json: the reference square twice over, as a material of the scene with an emissionMap and as
    quad.obj's own material, both reading tex.png, side by side in a 2n × n image."""
    scene = {
        "image": {"width": 2 * n, "height": n},
        "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "projection": "orthographic", "height": 2},
        "globalAmbient": [0, 0, 0],
        "lights": [{"type": "point", "diffuse": [0, 0, 0], "specular": [0, 0, 0]}],
        "materials": {"glow": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "emission": [1, 1, 1],
                               "emissionMap": "tex.png", "textureFilter": "nearest"},
                      "same-file": {"diffuseMap": "./tex.png"}},
        "objects": [{"mesh": "quad.obj", "material": "glow", "transform": {"translate": [-1, 0, 0]}},
                    {"mesh": "quad.obj", "transform": {"translate": [1, 0, 0]}}],
    }
    (folder / "scene.json").write_text(json.dumps(scene))
    return folder / "scene.json"


@pytest.fixture
def textured_scene(tmp_path):
    n = 16
    image = noise_image(n, n, 3, seed=7)
    write_png(tmp_path / "tex.png", image)
    write_quad_obj(tmp_path, "tex.png")
    return write_scene(tmp_path, n), image


def test_loaded_scene_has_textures_and_draws_them(textured_scene, cli, tmp_path):
    path, image = textured_scene
    scene = phong.load(str(path))
    glow = scene.materials["glow"]
    assert isinstance(glow.emission_map, phong.Texture) and glow.texture_filter == "nearest"
    assert glow.emission_map.name == str(tmp_path / "tex.png")
    assert np.array_equal(glow.emission_map.pixels()[:, :, :3], image)
    # One image file, decoded once: the same object in every material that names it (the OBJ's too).
    assert scene.materials["same-file"].diffuse_map is glow.emission_map
    assert scene.materials["quad.obj:glow"].emission_map is glow.emission_map
    # The OBJ's uvs, v flipped to point down (phong/mesh.h).
    np.testing.assert_array_equal(scene.objects[0].mesh.uvs, QUAD_UV)
    color = phong.Renderer().render(scene)["color"]
    assert np.array_equal(color, np.concatenate([image, image], axis=1))
    # The command line draws the file to the same bytes.
    subprocess.run([cli, "render", str(path), "-o", str(tmp_path / "cli.png")], check=True, capture_output=True)
    assert np.array_equal(read_png_rgb(tmp_path / "cli.png"), color)


def test_a_missing_map_of_a_scene_file_gets_the_cli_message(textured_scene, cli, tmp_path):
    path, image = textured_scene
    (tmp_path / "tex.png").unlink()
    with pytest.raises(phong.FileError) as e:
        phong.load(str(path))
    assert e.value.where == "materials.glow.emissionMap" and str(tmp_path / "tex.png") in e.value.message
    r = subprocess.run([cli, "render", str(path), "-o", str(tmp_path / "out.png")], capture_output=True, text=True)
    assert r.returncode != 0 and str(e.value) in r.stderr


def test_map_paths_in_threads(textured_scene):
    # Materials naming one file, converted in four threads at once: each frame the same bytes.
    path, image = textured_scene
    scenes = [quad_scene(16, emissive(str(path.parent / "tex.png"), texture_filter="nearest")) for _ in range(4)]
    results, errors = [], []

    def draw(scene):
        try:
            renderer = phong.Renderer(threads=1)
            results.extend(renderer.render(scene)["color"] for _ in range(20))
        except Exception as e:  # reported below: an assertion in a thread would be lost
            errors.append(e)

    threads = [threading.Thread(target=draw, args=(s,)) for s in scenes]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(results) == 80 and all(np.array_equal(c, image) for c in results)


def test_to_json_writes_the_map_paths_and_reads_back(textured_scene, tmp_path):
    path, image = textured_scene
    scene = phong.load(str(path))
    expected = phong.Renderer().render(scene)["color"]
    # Saved beside the original: the paths as the scene file wrote them.
    text = scene.to_json(str(tmp_path / "again.json"))
    materials = json.loads(text)["materials"]
    assert materials["glow"]["emissionMap"] == "tex.png" and materials["glow"]["textureFilter"] == "nearest"
    assert materials["same-file"]["diffuseMap"] == "tex.png"
    again = phong.Scene.from_json(text, str(tmp_path / "again.json"))
    assert np.array_equal(phong.Renderer().render(again)["color"], expected)
    # Saved elsewhere: a path that still finds the file from there.
    (tmp_path / "sub").mkdir()
    scene.save(str(tmp_path / "sub" / "moved.json"))
    written = json.loads((tmp_path / "sub" / "moved.json").read_text())["materials"]["glow"]["emissionMap"]
    assert (tmp_path / "sub" / written).resolve() == (tmp_path / "tex.png").resolve()
    moved = phong.load(str(tmp_path / "sub" / "moved.json"))
    assert np.array_equal(phong.Renderer().render(moved)["color"], expected)


def test_map_paths_from_python_are_relative_to_the_source_path(textured_scene, tmp_path, monkeypatch):
    path, image = textured_scene
    scene = phong.load(str(path))
    expected = phong.Renderer().render(scene)["color"]
    monkeypatch.chdir(tmp_path.parent)  # a relative path would not be found from here
    scene.materials["glow"].emission_map = "tex.png"
    assert np.array_equal(phong.Renderer().render(scene)["color"], expected)
    assert json.loads(scene.to_json(str(path)))["materials"]["glow"]["emissionMap"] == "tex.png"
    scene.materials["glow"].emission_map = pathlib.Path(tmp_path / "tex.png")  # os.PathLike, absolute
    assert np.array_equal(phong.Renderer().render(scene)["color"], expected)
    # Without a source path, relative to the current directory.
    monkeypatch.chdir(tmp_path)
    plain = quad_scene(16, emissive("tex.png", texture_filter="nearest"))
    assert np.array_equal(phong.Renderer().render(plain)["color"], image)


def test_numpy_textures_have_no_file_to_write(textured_scene):
    path, image = textured_scene
    scene = phong.load(str(path))
    scene.materials["glow"].emission_map = phong.Texture(image)
    with pytest.raises(phong.Error) as e:
        scene.to_json(str(path))
    assert e.value.where == "materials.glow.emissionMap"


def test_meshes_round_trip_with_their_uvs(textured_scene):
    path, image = textured_scene
    scene = phong.load(str(path))
    expected = phong.Renderer().render(scene)["color"]
    loaded = scene.objects[0].mesh
    rebuilt = phong.Mesh(loaded.vertices, loaded.faces, normals=loaded.normals, uvs=loaded.uvs)
    assert rebuilt.uvs.dtype == np.float32 and not rebuilt.uvs.flags.writeable
    scene.objects[0] = phong.Object(rebuilt, material="glow", transform=scene.objects[0].transform)
    scene.objects[1] = phong.Object(rebuilt, material="quad.obj:glow", transform=scene.objects[1].transform)
    assert np.array_equal(phong.Renderer().render(scene)["color"], expected)


def test_deepcopy_shares_the_immutable_images_and_meshes(textured_scene):
    path, image = textured_scene
    scene = phong.load(str(path))
    other = copy.deepcopy(scene)
    assert other.materials["glow"].emission_map is scene.materials["glow"].emission_map
    assert other.objects[0].mesh is scene.objects[0].mesh and other.materials is not scene.materials
    assert np.array_equal(phong.Renderer().render(other)["color"], phong.Renderer().render(scene)["color"])


def test_checkerboard_on_a_plane():
    # docs/python.md's example: 8 × 8 squares of 4 texels, magnified 4× onto a square seen from the front;
    # with nearest texels each pixel is the square it lies in.
    squares = (np.indices((32, 32)) // 4).sum(axis=0) % 2
    board = np.where(squares[:, :, None] == 1, np.uint8(230), np.uint8(25)).repeat(3, axis=2)
    scene = quad_scene(128, emissive(phong.Texture(board, name="checker"), texture_filter="nearest"))
    color = phong.Renderer().render(scene)["color"]
    assert np.array_equal(color, board.repeat(4, axis=0).repeat(4, axis=1))
