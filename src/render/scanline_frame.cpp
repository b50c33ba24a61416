// The reference renderer as a FrameRenderer: the scanline frame (render/scanline_frame.h) with nothing
// watching it.
#include "render/scanline_frame.h"

#include "render/frame.h"

namespace phong::render {

namespace {

class ScanlineFrame final : public FrameRenderer {
 public:
  void render(const PreparedScene& scene, const ImageView& image, RenderStats& stats) override {
    NullObserver none;
    drawScanlineFrame(scene, image, buffers_, stats, none);
  }

 private:
  ScanlineBuffers buffers_;
};

}  // namespace

std::unique_ptr<FrameRenderer> makeScanlineRenderer() { return std::make_unique<ScanlineFrame>(); }

}  // namespace phong::render
