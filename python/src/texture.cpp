// phong.Texture (bindings.h): numpy images and image files in, the library's immutable Texture shared by
// the materials that use it, its texels out as numpy copies.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include <pybind11/numpy.h>

#include "bindings.h"
#include "phong/error.h"

namespace phong::python {

namespace {

namespace fs = std::filesystem;


// An (H, W) grey, (H, W, 3) RGB or (H, W, 4) RGBA uint8 array into the library's texels (r in the low
// byte, row 0 the top row, as numpy's row 0). Grey repeats its value in r, g and b; a missing alpha is 255.
std::shared_ptr<Texture> textureFromArray(py::handle object, const std::string& name) {
  constexpr const char* expected = "an (H, W, 3) or (H, W, 4) uint8 array, or (H, W) for grey";
  py::array a = py::array::ensure(object);
  if (!a) fail("array", std::string("expected ") + expected + ", got " + std::string(py::str(py::type::of(object))));
  const bool shapeOk = a.ndim() == 2 || (a.ndim() == 3 && (a.shape(2) == 3 || a.shape(2) == 4));
  if (!a.dtype().is(py::dtype::of<std::uint8_t>()) || !shapeOk)
    fail("array", std::string("expected ") + expected + ", got shape " + shapeText(a) + " dtype " +
                      std::string(py::str(a.dtype())));
  const py::ssize_t height = a.shape(0), width = a.shape(1), channels = a.ndim() == 2 ? 1 : a.shape(2);
  // The library's limit for image files (OpenGL's usual GL_MAX_TEXTURE_SIZE) holds for arrays too.
  if (width < 1 || height < 1 || width > kMaxTextureSide || height > kMaxTextureSide)
    fail("array", "a texture is 1 to " + std::to_string(kMaxTextureSide) + " texels on a side, got shape " +
                      shapeText(a));
  const auto pixels = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  const std::uint8_t* p = pixels.data();
  std::vector<std::uint32_t> rgba(static_cast<std::size_t>(width * height));
  {
    py::gil_scoped_release release;  // the array is ours (a contiguous copy or held by `pixels`)
    for (std::size_t i = 0; i < rgba.size(); ++i, p += channels) {
      const std::uint32_t r = p[0], g = channels == 1 ? r : p[1], b = channels == 1 ? r : p[2];
      const std::uint32_t alpha = channels == 4 ? p[3] : 255;
      rgba[i] = r | g << 8 | b << 16 | alpha << 24;
    }
  }
  return std::make_shared<Texture>(name, static_cast<int>(width), static_cast<int>(height), std::move(rgba));
}

// The (H, W, 4) uint8 image, a read-only copy. Level 0 is the image under either colour space; the linear
// chain is the one every linear render builds anyway.
py::array_t<std::uint8_t> pixelsOf(const Texture& t) {
  const MipLevel& image = t.levels(ColorSpace::Linear)[0];
  py::array_t<std::uint8_t> out({image.height, image.width, 4});
  std::memcpy(out.mutable_data(), image.texels.data(), image.texels.size() * sizeof(std::uint32_t));
  out.attr("flags").attr("writeable") = false;
  return out;
}

// Files loaded from Python, by absolute path, while a texture of theirs is alive (a material, a Renderer's
// prepared scene or a Python object holds it).
struct LoadedFile {
  std::weak_ptr<const Texture> texture;
  std::uintmax_t size = 0;
  fs::file_time_type modified;
};
std::mutex loadedMutex;
std::map<std::string, LoadedFile> loaded;

}  // namespace

std::shared_ptr<const Texture> loadTextureShared(const std::string& path) {
  std::error_code ec;
  const std::string key = fs::absolute(path, ec).lexically_normal().string();
  const std::uintmax_t size = fs::file_size(path, ec);
  const fs::file_time_type modified = ec ? fs::file_time_type{} : fs::last_write_time(path, ec);
  if (ec || key.empty()) return loadTexture(path);  // missing or unreadable: the library says which
  {
    std::lock_guard lock(loadedMutex);
    if (auto it = loaded.find(key); it != loaded.end()) {
      const LoadedFile& file = it->second;
      if (auto texture = file.texture.lock(); texture && file.size == size && file.modified == modified) return texture;
    }
  }
  std::shared_ptr<const Texture> texture;
  {
    py::gil_scoped_release release;
    texture = loadTexture(path);
  }
  std::lock_guard lock(loadedMutex);
  std::erase_if(loaded, [](const auto& entry) { return entry.second.texture.expired(); });
  loaded[key] = LoadedFile{texture, size, modified};
  return texture;
}

py::object textureToPython(const std::shared_ptr<const Texture>& texture) {
  if (!texture) return py::none();
  return py::cast(std::const_pointer_cast<Texture>(texture));
}

void bindTexture(py::module_& m) {
  py::class_<Texture, std::shared_ptr<Texture>>(m, "Texture", R"(An image a material's map reads; immutable, shared by the materials that use it.

Texture(array, name="")
  array  (H, W, 3) or (H, W, 4) uint8 (RGB or RGBA; alpha is kept but never used), or (H, W) uint8 grey;
         row 0 is the top row, read by v = 0
  name   for messages, and the file a scene file names when the scene is saved (a texture made from an
         array has none: to_json raises phong.Error)
Texture.load(path) reads a PNG, JPEG, TGA or BMP file (name: the path).
Raises phong.Error for a wrong shape or dtype or a side beyond 16384 texels, phong.FileError for a missing
or unreadable file, phong.Error for one that is not an image.

The texture of a material loaded from a scene file is the same Python object for every material that
uses the file; two Texture objects are equal when they are the same image (the same C++ texture).)")
      .def(py::init(&textureFromArray), py::arg("array"), py::arg("name") = "")
      .def_static(
          "load",
          [](py::handle path) {
            if (!py::isinstance<py::str>(path) && !py::hasattr(path, "__fspath__"))
              fail("path", "expected an image file's path (str or os.PathLike), got " +
                               std::string(py::str(py::type::of(path).attr("__name__"))));
            const auto p = py::cast<std::string>(py::module_::import("os").attr("fspath")(path));
            return std::const_pointer_cast<Texture>(loadTextureShared(p));
          },
          py::arg("path"),
          "Reads an image file (PNG, JPEG, TGA, BMP). A file already loaded from Python and unchanged since "
          "gives the same Texture while that one is in use.")
      .def_property_readonly("width", &Texture::width)
      .def_property_readonly("height", &Texture::height)
      .def_property_readonly("name", &Texture::name)
      .def_property_readonly("shape", [](const Texture& t) { return py::make_tuple(t.height(), t.width(), 4); },
                             "(H, W, 4), the shape of pixels()")
      .def("pixels", &pixelsOf, "The image as an (H, W, 4) uint8 RGBA array (a read-only copy), row 0 the top row.")
      // Immutable: a copy is the texture itself (copy.deepcopy of a Scene shares its images, as its meshes).
      .def("__copy__", [](py::object self) { return self; })
      .def("__deepcopy__", [](py::object self, py::handle) { return self; }, py::arg("memo"))
      .def("__eq__", [](const Texture& a, py::handle b) {
        return py::isinstance<Texture>(b) && &a == &py::cast<const Texture&>(b);
      })
      .def("__hash__", [](const Texture& t) { return std::hash<const Texture*>{}(&t); })
      .def("__repr__", [](const Texture& t) {
        return "phong.Texture(" + std::to_string(t.width()) + "×" + std::to_string(t.height()) +
               (t.name().empty() ? "" : ", name='" + t.name() + "'") + ")";
      });
}

}  // namespace phong::python
