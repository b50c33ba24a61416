// phong.Renderer and phong.explain (bindings.h): the scene converted with the GIL held, then the frame drawn
// with it released, into numpy arrays allocated before.
#include <algorithm>
#include <cstdint>
#include <map>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "phong/aov.h"
#include "phong/error.h"
#include "phong/explain.h"
#include "phong/names.h"
#include "phong/render.h"
#include "phong/scene_io.h"

namespace phong::python {

namespace {

// The outputs render() may be asked for: the fast renderer's colour, and the reference renderer's per-pixel
// images (phong/aov.h) in the forms a dataset pipeline wants.
enum class Output {
  Color, Depth, ObjectId, TriangleId, Normal, Ambient, Diffuse, Specular, Emission, Coverage, Albedo, Uv
};
constexpr std::pair<const char*, Output> kOutputs[] = {
    {"color", Output::Color},       {"depth", Output::Depth},       {"object_id", Output::ObjectId},
    {"triangle_id", Output::TriangleId}, {"normal", Output::Normal}, {"ambient", Output::Ambient},
    {"diffuse", Output::Diffuse},   {"specular", Output::Specular}, {"emission", Output::Emission},
    {"coverage", Output::Coverage}, {"albedo", Output::Albedo},     {"uv", Output::Uv}};

Output outputFromName(const std::string& name) {
  for (const auto& [n, o] : kOutputs)
    if (name == n) return o;
  std::string names;
  for (const auto& [n, o] : kOutputs) names += std::string(names.empty() ? "" : ", ") + n;
  throw Error(ErrorCode::Usage, "", "aovs", "unknown AOV '" + name + "' (expected " + names + ")");
}

template <class T>
py::array_t<T> imageArray(int width, int height, int channels) {
  if (channels == 1) return py::array_t<T>({height, width});
  return py::array_t<T>({height, width, channels});
}

class PyRenderer {
 public:
  explicit PyRenderer(int threads, std::optional<std::string> rasterizer) {
    if (threads < 0)
      throw Error(ErrorCode::Usage, "", "threads", "must be 0 (one per core) or more, got " + std::to_string(threads));
    options_.threads = threads;
    if (rasterizer) {
      const auto r = fromName<Rasterizer>(*rasterizer);
      if (!r) throw Error(ErrorCode::Usage, "", "rasterizer", unknownNameMessage<Rasterizer>(*rasterizer));
      options_.rasterizer = *r;
    }
  }

  py::dict render(py::handle pyScene, const std::vector<std::string>& names) {
    std::vector<Output> outputs;
    for (const std::string& n : names) outputs.push_back(outputFromName(n));
    const Scene scene = sceneFromPython(pyScene);
    checkImageSize(scene);
    const int w = scene.image.width, h = scene.image.height;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    // Colour, depth, ids and normals come from one frame of the fast renderer (GeometryOutputs: renderAovs'
    // values); the terms, coverage, albedo and uv from the reference's per-term frame (phong/aov.h).
    auto geometric = [](Output o) {
      return o == Output::Color || o == Output::Depth || o == Output::ObjectId || o == Output::TriangleId ||
             o == Output::Normal;
    };
    std::map<Output, py::array> arrays;
    GeometryOutputs geometry;
    bool needAovs = false;
    for (Output o : outputs) {
      if (arrays.count(o)) continue;
      switch (o) {
        case Output::Color: arrays[o] = imageArray<std::uint8_t>(w, h, 3); break;
        case Output::Depth: {
          auto a = imageArray<float>(w, h, 1);
          geometry.viewDepth = std::span(a.mutable_data(), n);
          arrays[o] = a;
          break;
        }
        case Output::ObjectId:
        case Output::TriangleId: {
          // ids: the library's background kNoId is 0xFFFFFFFF, which is −1 as an int32.
          auto a = imageArray<std::int32_t>(w, h, 1);
          (o == Output::ObjectId ? geometry.objectId : geometry.triangleId) =
              std::span(reinterpret_cast<std::uint32_t*>(a.mutable_data()), n);
          arrays[o] = a;
          break;
        }
        case Output::Normal: {
          auto a = imageArray<float>(w, h, 3);
          geometry.normal = std::span(reinterpret_cast<glm::vec3*>(a.mutable_data()), n);
          arrays[o] = a;
          break;
        }
        default: needAovs = true;
      }
    }
    const bool frame = std::any_of(outputs.begin(), outputs.end(), geometric);
    AovBuffers aovs;
    {
      py::gil_scoped_release release;
      if (frame) {
        const auto color = arrays.find(Output::Color);
        // Without a colour array the frame's colours go to the Renderer's scratch (an empty span).
        std::span<std::uint8_t> rgb;
        if (color != arrays.end()) rgb = std::span(static_cast<std::uint8_t*>(color->second.mutable_data()), n * 3);
        drawInto(scene, rgb, geometry);
      }
      if (needAovs) {
        if (!frame) checkScene(scene);  // drawInto checked it otherwise
        aovs = renderAovs(scene);
      }
    }
    py::dict result;
    for (std::size_t i = 0; i < outputs.size(); ++i)
      result[py::str(names[i])] = geometric(outputs[i]) ? py::object(arrays[outputs[i]]) : aovArray(aovs, outputs[i]);
    return result;
  }

  void renderInto(py::handle pyScene, py::array color) {
    const Scene scene = sceneFromPython(pyScene);
    checkImageSize(scene);
    const int w = scene.image.width, h = scene.image.height;
    if (!color.dtype().is(py::dtype::of<std::uint8_t>()) || color.ndim() != 3 || color.shape(0) != h ||
        color.shape(1) != w || color.shape(2) != 3 || !(color.flags() & py::array::c_style) || !color.writeable())
      throw Error(ErrorCode::Usage, "", "color",
                  "expected a writeable C-contiguous (" + std::to_string(h) + ", " + std::to_string(w) +
                      ", 3) uint8 array");
    auto* data = static_cast<std::uint8_t*>(color.mutable_data());
    py::gil_scoped_release release;
    drawInto(scene, std::span(data, static_cast<std::size_t>(w) * h * 3));
  }

  py::dict stats() {
    std::lock_guard lock(mutex_);
    py::dict d;
    if (!renderer_) return d;
    const RenderStats& s = renderer_->stats();
    d["triangles_in"] = s.trianglesIn;
    d["triangles_culled"] = s.trianglesCulled;
    d["triangles_clipped"] = s.trianglesClipped;
    d["triangles_rasterized"] = s.trianglesRasterized;
    d["fragments"] = s.fragments;
    d["pixels_shaded"] = s.pixelsShaded;
    d["simd"] = std::string(nameOf(s.simd));
    return d;
  }

 private:
  RenderOptions options_;
  std::unique_ptr<Renderer> renderer_;
  // A Renderer draws one frame at a time: a phong.Renderer shared by threads takes turns (one per thread
  // draws in parallel).
  std::mutex mutex_;
  std::vector<std::uint8_t> scratch_;  // the colours of a frame drawn for its geometry alone

  // The arrays are sized before the scene is checked in full (which Renderer::update does only when the
  // scene changed): a size the scene file would refuse gets the file's message, and nothing is allocated.
  static void checkImageSize(const Scene& scene) {
    const int w = scene.image.width, h = scene.image.height;
    if (w < 1 || h < 1 || w > kDefaultMaxImageSide || h > kDefaultMaxImageSide) checkScene(scene);
  }

  // Without the GIL. The Renderer prepares only what changed since its last frame (Renderer::update).
  // An empty `rgb`: the colours go to scratch_ (a frame drawn for its geometry alone).
  void drawInto(const Scene& scene, std::span<std::uint8_t> rgb, const GeometryOutputs& geometry = {}) {
    std::lock_guard lock(mutex_);
    if (!renderer_) {
      checkScene(scene);
      renderer_ = std::make_unique<Renderer>(scene, options_);
    } else {
      renderer_->update(scene);
    }
    if (rgb.empty()) {
      scratch_.resize(static_cast<std::size_t>(scene.image.width) * scene.image.height * 3);
      rgb = scratch_;
    }
    renderer_->renderInto(rgb, 0, geometry);
  }

  static py::object aovArray(const AovBuffers& b, Output o) {
    const std::size_t n = static_cast<std::size_t>(b.width) * b.height;
    auto vec3s = [&](const std::vector<glm::vec3>& v) {
      py::array_t<float> a = imageArray<float>(b.width, b.height, 3);
      std::memcpy(a.mutable_data(), v.data(), n * sizeof(glm::vec3));
      return py::object(a);
    };
    // ids: the library's background kNoId is 0xFFFFFFFF, which is −1 as an int32.
    auto ids = [&](const std::vector<std::uint32_t>& v) {
      py::array_t<std::int32_t> a = imageArray<std::int32_t>(b.width, b.height, 1);
      std::memcpy(a.mutable_data(), v.data(), n * sizeof(std::uint32_t));
      return py::object(a);
    };
    switch (o) {
      case Output::Depth: {
        py::array_t<float> a = imageArray<float>(b.width, b.height, 1);
        std::memcpy(a.mutable_data(), b.viewDepth.data(), n * sizeof(float));
        return a;
      }
      case Output::ObjectId: return ids(b.objectId);
      case Output::TriangleId: return ids(b.triangleId);
      case Output::Normal: return vec3s(b.normal);
      case Output::Ambient: return vec3s(b.ambient);
      case Output::Diffuse: return vec3s(b.diffuse);
      case Output::Specular: return vec3s(b.specular);
      case Output::Emission: return vec3s(b.emission);
      case Output::Albedo: return vec3s(b.albedo);
      case Output::Uv: return vec3s(b.uv);
      case Output::Coverage: {
        py::array_t<std::uint32_t> a = imageArray<std::uint32_t>(b.width, b.height, 1);
        std::memcpy(a.mutable_data(), b.coverage.data(), n * sizeof(std::uint32_t));
        return a;
      }
      case Output::Color: break;
    }
    return py::none();
  }
};

}  // namespace

void bindRenderer(py::module_& m) {
  py::class_<PyRenderer>(m, "Renderer", R"(Draws phong.Scene objects into numpy arrays.

Renderer(threads=0, rasterizer="tiled")
  threads     worker threads of the tiled renderer, the calling thread included; 0 = one per core
  rasterizer  "tiled" (the default, fast) or "scanline" (the reference, one thread)

A Renderer keeps what it prepared (vertex normals, materials, worker threads) and, per frame, prepares again
only what changed since its last frame: moving the camera costs nothing per vertex. render and render_into
release the GIL while drawing. One Renderer per thread draws in parallel; a Renderer shared by threads is
safe, but its frames take turns.)")
      .def(py::init<int, std::optional<std::string>>(), py::arg("threads") = 0, py::arg("rasterizer") = py::none())
      .def("render", &PyRenderer::render, py::arg("scene"), py::arg("aovs") = std::vector<std::string>{"color"},
           R"(Renders `scene` and returns a dict name → numpy array, one per name of `aovs`:
  color        (H, W, 3) uint8, row 0 the top row: the same bytes as `phong render` writes
  depth        (H, W) float32: distance along the camera's viewing axis, in scene units; +inf for background
  object_id    (H, W) int32: index into scene.objects; -1 for background
  triangle_id  (H, W) int32: triangle index within its object (parts counted in order); -1 for background
  normal       (H, W, 3) float32: the world-space unit normal the pixel was lit with; 0 for background
  ambient, diffuse, specular, emission   (H, W, 3) float32: the equation's terms before clamping
  coverage     (H, W) uint32: fragments rasterized at the pixel
  albedo       (H, W, 3) float32: the diffuse colour at the point, Md·kd (Md without a diffuse map)
  uv           (H, W, 3) float32: the texture coordinates (u, v, 0) the pixel was shaded with, unwrapped
               (a repeated texture's u goes past 1); 0 for background and where the material has no maps
color, depth, object_id, triangle_id and normal come from one frame of the fast renderer (the geometry being
the reference's values, bit for bit: docs/aov.md); the terms, coverage, albedo and uv from the reference
renderer (phong/aov.h), which covers the same pixels; none of them is blended. Raises phong.Error for a bad scene or an unknown name.)")
      .def("render_into", &PyRenderer::renderInto, py::arg("scene"), py::kw_only(), py::arg("color"),
           "Renders the colour of `scene` into `color`, a writeable C-contiguous (H, W, 3) uint8 array: "
           "nothing is allocated.")
      .def_property_readonly("stats", &PyRenderer::stats, "Counters of the last frame (a dict).");

  m.def(
      "_explain",
      [](py::handle pyScene, int x, int y) {
        const Scene scene = sceneFromPython(pyScene);
        checkScene(scene);
        py::gil_scoped_release release;
        return explanationJson(explainPixel(scene, x, y));
      },
      py::arg("scene"), py::arg("x"), py::arg("y"));
}

}  // namespace phong::python
