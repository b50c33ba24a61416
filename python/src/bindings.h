// The Python module's C++ side (phong._core): plain wrappers of the library, declared here, one file each
// (errors.cpp, mesh.cpp, texture.cpp, scene_convert.cpp, renderer.cpp, batch.cpp, module.cpp). python/phong/ is the
// Python side.
#pragma once

#include <memory>

#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "phong/error.h"
#include "phong/mesh.h"
#include "phong/scene.h"
#include "phong/texture.h"

namespace phong::python {

namespace py = pybind11;

// phong.Error (a ValueError) and phong.FileError (phong.Error and OSError) carry the library's
// phong::Error: its message as str(e), and code, file, where, message as attributes.
void bindErrors(py::module_& m);

// phong.Mesh: an immutable mesh (its arrays checked by checkMesh), shared by the objects that draw it.
struct PyMesh {
  std::shared_ptr<const Mesh> mesh;
};
void bindMesh(py::module_& m);

// phong.Texture: the library's Texture itself, held by std::shared_ptr, so that a texture shared by C++
// materials is one Python object while Python holds it (pybind11 finds the live instance of a pointer).
// Immutable: Texture has no mutating member, so the const the library puts on it is dropped only to suit
// pybind11's holder.
void bindTexture(py::module_& m);
py::object textureToPython(const std::shared_ptr<const Texture>& texture);

// The texture of `path`, read with the library's loadTexture (phong::Error as it throws them), or the one
// already in use for that file when the file has not changed since (its size and modification time):
// materials that name a file are converted every frame, and reading it again each time would both cost
// the decoding and make the Renderer prepare the scene afresh (its textures would differ).
std::shared_ptr<const Texture> loadTextureShared(const std::string& path);

// The Python scene (python/phong/_scene.py's dataclasses) to a phong::Scene and back. Values of the wrong
// type raise phong.Error naming their place ("lights[1].diffuse"); ranges are checked later, by
// checkScene, with the scene file's messages.
Scene sceneFromPython(py::handle scene);
py::object sceneToPython(const Scene& scene);
void bindScenes(py::module_& m);

// phong.Renderer and phong.explain.
void bindRenderer(py::module_& m);

// phong.batch's job files and runs (batch.cpp).
void bindBatch(py::module_& m);

// The arrays' checks (mesh.cpp, texture.cpp): a bad array is an InvalidValue error naming its argument.
[[noreturn]] inline void fail(const std::string& where, const std::string& message) {
  throw Error(ErrorCode::InvalidValue, "", where, message);
}

// An array's shape as numpy prints it: "(4, 3)", "(5,)".
inline std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace phong::python
