// phong.Mesh (bindings.h): numpy arrays in, checked by the library's checkMesh, numpy copies out.
#include <cstdint>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "phong/error.h"

namespace phong::python {

namespace {


// An (N, columns) array of one of `dtypes`, as C-contiguous `T`s (numpy converts; the dtype check comes
// first, so nothing is converted silently from, say, strings or complex numbers).
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> rows(py::handle object, const char* name, py::ssize_t columns,
                                                               std::initializer_list<const char*> dtypes,
                                                               const char* expected) {
  py::array a = py::array::ensure(object);
  if (!a) fail(name, std::string("expected ") + expected + ", got " + std::string(py::str(py::type::of(object))));
  bool dtypeOk = false;
  for (const char* d : dtypes) dtypeOk = dtypeOk || a.dtype().is(py::dtype(d));
  if (!dtypeOk || a.ndim() != 2 || a.shape(1) != columns)
    fail(name, std::string("expected ") + expected + ", got shape " + shapeText(a) + " dtype " +
                   std::string(py::str(a.dtype())));
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

// A read-only (rows, columns) copy of `data`.
template <class T>
py::array_t<T> readOnlyCopy(const T* data, std::size_t rows, std::size_t columns) {
  py::array_t<T> out({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)});
  std::copy(data, data + rows * columns, out.mutable_data());
  out.attr("flags").attr("writeable") = false;
  return out;
}

PyMesh makeMesh(py::handle vertices, py::handle faces, py::handle normals, py::handle uvs, const std::string& name) {
  Mesh mesh;
  mesh.name = name;
  const auto V = rows<float>(vertices, "vertices", 3, {"float32", "float64"}, "an (N, 3) float32 or float64 array");
  const auto F = rows<std::int64_t>(faces, "faces", 3, {"int32", "int64", "uint32"},
                                     "an (M, 3) int32, int64 or uint32 array");
  mesh.positions.resize(static_cast<std::size_t>(V.shape(0)));
  std::copy(V.data(), V.data() + V.size(), &mesh.positions.data()->x);
  mesh.indices.resize(static_cast<std::size_t>(F.size()));
  for (py::ssize_t i = 0; i < F.size(); ++i) {
    const std::int64_t index = F.data()[i];
    // checkMesh sees 32-bit indices: one that does not fit is out of range before it is narrowed.
    if (index < 0 || index >= static_cast<std::int64_t>(mesh.positions.size()))
      fail("faces[" + std::to_string(i / 3) + "]", "index " + std::to_string(index) + " out of range (" +
                                                       std::to_string(mesh.positions.size()) + " vertices)");
    mesh.indices[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(index);
  }
  if (!normals.is_none()) {
    const auto N = rows<float>(normals, "normals", 3, {"float32", "float64"}, "an (N, 3) float32 or float64 array");
    mesh.normals.resize(static_cast<std::size_t>(N.shape(0)));
    std::copy(N.data(), N.data() + N.size(), &mesh.normals.data()->x);
  }
  if (!uvs.is_none()) {
    const auto T = rows<float>(uvs, "uvs", 2, {"float32", "float64"}, "an (N, 2) float32 or float64 array");
    mesh.uvs.resize(static_cast<std::size_t>(T.shape(0)));
    std::copy(T.data(), T.data() + T.size(), &mesh.uvs.data()->x);
  }
  checkMesh(mesh, name);
  return PyMesh{std::make_shared<const Mesh>(std::move(mesh))};
}

}  // namespace

void bindMesh(py::module_& m) {
  py::class_<PyMesh>(m, "Mesh", R"(A triangle mesh in its own object space; immutable, shared by the objects that draw it.

Mesh(vertices, faces, normals=None, uvs=None, name="")
  vertices  (N, 3) float32 or float64: positions
  faces     (M, 3) int32, int64 or uint32: vertex indices, counter-clockwise seen from the front
  normals   None (generated per the scene's `normals` mode) or (N, 3) float: one per vertex, normalised here
  uvs       None or (N, 2) float: texture coordinates (u, v) per vertex, (0, 0) the image's top-left
            corner and v down (row 0 of a phong.Texture at v = 0); needed by a material with maps
Raises phong.Error for a wrong shape or dtype, a non-finite vertex, normal or texture coordinate, a zero
normal, or an index out of range. Degenerate triangles are allowed (the renderer culls them).)")
      .def(py::init(&makeMesh), py::arg("vertices"), py::arg("faces"), py::arg("normals") = py::none(),
           py::arg("uvs") = py::none(), py::arg("name") = "")
      .def_property_readonly(
          "vertices", [](const PyMesh& p) { return readOnlyCopy(&p.mesh->positions.data()->x, p.mesh->positions.size(), 3); },
          "(N, 3) float32, read-only copy")
      .def_property_readonly(
          "faces",
          [](const PyMesh& p) { return readOnlyCopy(p.mesh->indices.data(), p.mesh->triangleCount(), 3); },
          "(M, 3) uint32, read-only copy")
      .def_property_readonly(
          "normals",
          [](const PyMesh& p) -> py::object {
            if (!p.mesh->hasNormals()) return py::none();
            return readOnlyCopy(&p.mesh->normals.data()->x, p.mesh->normals.size(), 3);
          },
          "(N, 3) float32 unit normals, or None")
      .def_property_readonly(
          "uvs",
          [](const PyMesh& p) -> py::object {
            if (!p.mesh->hasUvs()) return py::none();
            return readOnlyCopy(&p.mesh->uvs.data()->x, p.mesh->uvs.size(), 2);
          },
          "(N, 2) float32 texture coordinates (u, v), or None")
      // Immutable: a copy is the mesh itself (copy.deepcopy of a Scene shares its meshes, as Scene.copy does).
      .def("__copy__", [](py::object self) { return self; })
      .def("__deepcopy__", [](py::object self, py::handle) { return self; }, py::arg("memo"))
      .def_property_readonly("name", [](const PyMesh& p) { return p.mesh->name; })
      .def_property_readonly("triangle_count", [](const PyMesh& p) { return p.mesh->triangleCount(); })
      .def("__repr__", [](const PyMesh& p) {
        return "phong.Mesh(" + std::to_string(p.mesh->positions.size()) + " vertices, " +
               std::to_string(p.mesh->triangleCount()) + " triangles" + (p.mesh->hasUvs() ? ", uvs" : "") +
               (p.mesh->name.empty() ? "" : ", name='" + p.mesh->name + "'") + ")";
      });
}

}  // namespace phong::python
