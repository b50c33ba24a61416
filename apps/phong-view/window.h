// The viewer's window: SDL2 with an OpenGL 2 context (Mesa's software rasterizer is enough: the GPU draws
// only one textured rectangle and the panel), Dear ImGui on top, and the rendered frame as one texture.
//
// Everything SDL, OpenGL and ImGui's backends need is here, so the rest of the viewer sees a window that
// takes events, shows an RGB8 image at 1:1 and reads back what it shows.
#pragma once

#include <cstdint>
#include <string>

#include <SDL.h>

#include "phong/image.h"

namespace phong::view {

class Window {
 public:
  // Opens a window of `width` × `height` pixels and initialises ImGui for it. Throws std::runtime_error
  // (with SDL's message) when there is no display or no OpenGL.
  Window(const std::string& title, int width, int height);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  // Waits up to `timeoutMs` for an event (0: only polls); true when one was taken. ImGui sees it first.
  bool nextEvent(SDL_Event& event, int timeoutMs);

  void beginFrame();  // a new ImGui frame
  // Uploads `image` into the frame texture (resized as needed): one glTexSubImage2D per frame.
  void uploadFrame(const Image& image);
  int frameWidth() const { return textureWidth_; }  // the size of what was last uploaded
  int frameHeight() const { return textureHeight_; }
  // Draws the frame texture over [0, width) × [0, height) of the window (at 1:1 when that is its size,
  // else stretched, texels on blocks) and ImGui's lists over it; the caller may read the result before
  // present().
  void render(int width, int height);
  // The back buffer as drawn by render(), row 0 at the top.
  Image readPixels() const;
  void present();

  void setTitle(const std::string& title);
  int width() const;   // drawable size in pixels
  int height() const;
  void resize(int width, int height);

 private:
  SDL_Window* window_ = nullptr;
  SDL_GLContext context_ = nullptr;
  unsigned texture_ = 0;
  int textureWidth_ = 0, textureHeight_ = 0;
  int allocatedWidth_ = 0, allocatedHeight_ = 0;
};

}  // namespace phong::view
