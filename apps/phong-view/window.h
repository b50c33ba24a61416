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
  // The texture for ImGui's draw lists (ImTextureID), and the size of what was last uploaded.
  void* frameTexture() const;
  int frameWidth() const { return textureWidth_; }
  int frameHeight() const { return textureHeight_; }
  // The texture coordinates of the uploaded frame's bottom-right corner (the texture only grows).
  float frameU() const { return allocatedWidth_ ? float(textureWidth_) / float(allocatedWidth_) : 1.0f; }
  float frameV() const { return allocatedHeight_ ? float(textureHeight_) / float(allocatedHeight_) : 1.0f; }
  // Draws ImGui's lists over a cleared back buffer; the caller may then read it before present().
  void render();
  // The back buffer as drawn by render(), row 0 at the top.
  Image readPixels() const;
  void present();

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
