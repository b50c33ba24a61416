"""phong: the Phong reflection model and Phong shading on the CPU, exact to 1/255, from Python.

    import phong, numpy as np
    scene = phong.load("scene.json")          # a scene file, or a mesh file framed and lit like `phong render`
    out = phong.Renderer().render(scene, aovs=("color", "depth", "object_id"))
    out["color"]                              # (H, W, 3) uint8, the bytes `phong render` writes

docs/python.md walks through it; help(phong.Renderer) lists every output.
"""
import json as _json
import os as _os
import sys as _sys

from . import _core
from ._core import Error, FileError, Mesh, Renderer, Texture, __version__
from ._scene import (Camera, DirectionalLight, Image, Light, Material, Object, PointLight, Scene,
                     SpotLight)
from ._views import render_views
from . import batch

__all__ = ["Error", "FileError", "Mesh", "Renderer", "Texture", "Camera", "DirectionalLight", "Image", "Light",
           "Material", "Object", "PointLight", "Scene", "SpotLight", "load", "explain", "lighting_models",
           "render_views", "batch", "__version__"]

# Formats only Assimp reads (glTF, GLB, ...) are imported in a child process; in an interpreter, which may
# run threads, that child is this interpreter started afresh (posix_spawn, not fork), importing only this
# package from where it is now. The OBJ, PLY and STL readers run in-process and need no child.
if _sys.executable:
    _core._set_assimp_helper([
        _sys.executable, "-c",
        "import os, sys; sys.path.insert(0, %r); from phong import _core; os._exit(_core._assimp_helper(sys.argv[1]))"
        % _os.path.dirname(_os.path.dirname(_os.path.abspath(__file__)))])


def load(path: str) -> Scene:
    """Loads a scene file (.json) or a bare mesh file (OBJ, PLY, STL, glTF, ...) framed and lit as
    `phong render` does. Raises phong.FileError for a missing or unreadable file, phong.Error for bad
    content, with the command line's message."""
    return _core._load(str(path))


def explain(scene: Scene, x: int, y: int) -> dict:
    """Why pixel (x, y) has its colour: the fields of `phong explain --json` (docs/explain.md)."""
    return _json.loads(_core._explain(scene, x, y))


def lighting_models() -> list:
    """The lighting models, as the library lists them: for each a dict with name (Scene.lighting's value),
    title, source, the diffuse and specular formulas, uses_shininess, parameters (each a dict: name,
    default, min, max, integer, meaning; Material.parameters' keys) and quantities (name, formula: what
    explain reports per light)."""
    return _core._lighting_models()
