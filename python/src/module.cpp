// phong._core: the library's C++ side of `import phong` (python/phong/__init__.py re-exports it).
#include "bindings.h"
#include "phong/render.h"
#include "phong/simd.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "phong's C++ side; use the package `phong`.";
  phong::python::bindErrors(m);
  phong::python::bindMesh(m);
  phong::python::bindTexture(m);
  phong::python::bindScenes(m);
  phong::python::bindRenderer(m);
  phong::python::bindBatch(m);
  m.attr("__version__") = PHONG_VERSION;
}
