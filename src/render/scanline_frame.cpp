// The reference renderer as a FrameRenderer: the scanline frame (render/scanline_frame.h) with nothing
// watching it, or, when the geometry of the visible surface is wanted, an observer that writes it.
#include "render/scanline_frame.h"

#include "render/frame.h"
#include "render/surface_geometry.h"

namespace phong::render {

namespace {

// Writes the geometry of every fragment that passes the depth test (a nearer one overwrites it), by the
// function renderAovs writes its geometry with: the same values.
struct GeometryObserver {
  const PreparedScene& scene;
  const GeometryOutputs& out;
  const PreparedPart* part = nullptr;
  std::size_t t = 0;
  TriangleConstants k;

  GeometryObserver(const PreparedScene& s, const GeometryOutputs& o) : scene(s), out(o) {}

  void triangle(std::size_t p, std::size_t triangle, const TriangleConstants& constants) {
    part = &scene.parts[p];
    t = triangle;
    k = constants;
  }
  void fragment(int, int) {}
  void write(int x, int y, float z, const pipeline::Varyings& v, const glm::vec3&, const glm::vec3&,
             const raster::SpanState&, const texture::Texels&) {
    writeGeometry(out, static_cast<std::size_t>(y) * scene.image.width + x, surfaceGeometry(scene, *part, t, k, z, v.pWorld, v.nWorld));
  }
  void sample(int, int, int, float, const std::uint8_t*) {}  // drawn with one sample only
};

class ScanlineFrame final : public FrameRenderer {
 public:
  void render(const PreparedScene& scene, const ImageView& image, RenderStats& stats,
              const GeometryOutputs& geometry) override {
    NullObserver none;
    if (geometry.empty()) return drawScanlineFrame(scene, image, buffers_, stats, none);
    clearGeometry(geometry, static_cast<std::size_t>(scene.image.width) * static_cast<std::size_t>(scene.image.height));
    GeometryObserver observer(scene, geometry);
    if (scene.settings.samples == 1) return drawScanlineFrame(scene, image, buffers_, stats, observer);
    // Multisampled: the geometry is the one-sample frame's (phong/render.h), drawn once more at the pixel
    // centres, into an image of its own that nobody reads and with stats of its own.
    drawScanlineFrame(scene, image, buffers_, stats, none);
    if (centres_.width != scene.image.width || centres_.height != scene.image.height)
      centres_.resize(scene.image.width, scene.image.height);
    RenderStats centreStats;
    drawScanlineFrame(scene, centres_.view(), centreBuffers_, centreStats, observer, 1);
  }

 private:
  ScanlineBuffers buffers_;
  Image centres_;                  // multisampled frames with geometry: the one-sample frame's colours
  ScanlineBuffers centreBuffers_;  // and buffers
};

}  // namespace

std::unique_ptr<FrameRenderer> makeScanlineRenderer() { return std::make_unique<ScanlineFrame>(); }

}  // namespace phong::render
