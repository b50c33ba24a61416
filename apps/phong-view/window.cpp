// The viewer's window (window.h): SDL2 + OpenGL 2 + Dear ImGui's SDL2 and OpenGL 2 backends.
//
// The frame texture is sampled with GL_NEAREST and drawn at exactly its size on integer pixel edges, with
// a white vertex colour: every texel lands on one pixel unchanged, so the window shows the renderer's
// bytes (tests/viewer checks it against `phong render`).
#include "window.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <SDL_opengl.h>
#include <backends/imgui_impl_opengl2.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

namespace phong::view {

Window::Window(const std::string& title, int width, int height) {
  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_TIMER) != 0)
    throw std::runtime_error(std::string("cannot start SDL video: ") + SDL_GetError());
  SDL_GL_SetAttribute(SDL_GL_RED_SIZE, 8);
  SDL_GL_SetAttribute(SDL_GL_GREEN_SIZE, 8);
  SDL_GL_SetAttribute(SDL_GL_BLUE_SIZE, 8);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 2);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 1);
  window_ = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, width, height,
                             SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE);
  if (!window_) {
    const std::string error = SDL_GetError();
    SDL_Quit();
    throw std::runtime_error("cannot open a window: " + error);
  }
  context_ = SDL_GL_CreateContext(window_);
  if (!context_) {
    const std::string error = SDL_GetError();
    SDL_DestroyWindow(window_);
    SDL_Quit();
    throw std::runtime_error("cannot create an OpenGL context: " + error);
  }
  SDL_GL_MakeCurrent(window_, context_);
  SDL_GL_SetSwapInterval(0);  // the frame rate is the renderer's, not the display's
  SDL_EventState(SDL_DROPFILE, SDL_ENABLE);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  // An opaque panel: its pixels are ImGui's own colours, not a blend with the frame.
  ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 1.0f;
  ImGui_ImplSDL2_InitForOpenGL(window_, context_);
  ImGui_ImplOpenGL2_Init();

  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Window::~Window() {
  glDeleteTextures(1, &texture_);
  ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext();
  SDL_GL_DeleteContext(context_);
  SDL_DestroyWindow(window_);
  SDL_Quit();
}

bool Window::nextEvent(SDL_Event& event, int timeoutMs) {
  const bool got = timeoutMs > 0 ? SDL_WaitEventTimeout(&event, timeoutMs) == 1 : SDL_PollEvent(&event) == 1;
  if (got) ImGui_ImplSDL2_ProcessEvent(&event);
  return got;
}

void Window::beginFrame() {
  ImGui_ImplOpenGL2_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  ImGui::NewFrame();
}

void Window::uploadFrame(const Image& image) {
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (image.width > allocatedWidth_ || image.height > allocatedHeight_) {
    // Grown only, so that a progressive (smaller) frame does not reallocate.
    allocatedWidth_ = std::max(allocatedWidth_, image.width);
    allocatedHeight_ = std::max(allocatedHeight_, image.height);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, allocatedWidth_, allocatedHeight_, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 nullptr);
  }
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGB, GL_UNSIGNED_BYTE,
                  image.rgb.data());
  textureWidth_ = image.width;
  textureHeight_ = image.height;
}

void Window::render(int width, int height) {
  ImGui::Render();
  const ImGuiIO& io = ImGui::GetIO();
  const int windowWidth = static_cast<int>(io.DisplaySize.x), windowHeight = static_cast<int>(io.DisplaySize.y);
  glViewport(0, 0, windowWidth, windowHeight);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);

  // The frame: one textured rectangle, without blending (it is opaque) and with the texel replacing the
  // colour, in a pixel-exact projection with y down like the image's rows.
  if (textureWidth_ > 0) {
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, windowWidth, windowHeight, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    const float u = static_cast<float>(textureWidth_) / static_cast<float>(allocatedWidth_);
    const float v = static_cast<float>(textureHeight_) / static_cast<float>(allocatedHeight_);
    const float w = static_cast<float>(width), h = static_cast<float>(height);
    glBegin(GL_QUADS);
    glTexCoord2f(0, 0);
    glVertex2f(0, 0);
    glTexCoord2f(u, 0);
    glVertex2f(w, 0);
    glTexCoord2f(u, v);
    glVertex2f(w, h);
    glTexCoord2f(0, v);
    glVertex2f(0, h);
    glEnd();
    glDisable(GL_TEXTURE_2D);
  }
  ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
}

Image Window::readPixels() const {
  glFinish();
  Image image;
  image.resize(width(), height());
  std::vector<std::uint8_t> rows(image.rgb.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, image.width, image.height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  // OpenGL's row 0 is the bottom one.
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::copy_n(&rows[static_cast<std::size_t>(image.height - 1 - y) * stride], stride, image.pixel(0, y));
  return image;
}

void Window::present() { SDL_GL_SwapWindow(window_); }

int Window::width() const {
  int w = 0, h = 0;
  SDL_GL_GetDrawableSize(window_, &w, &h);
  return w;
}

int Window::height() const {
  int w = 0, h = 0;
  SDL_GL_GetDrawableSize(window_, &w, &h);
  return h;
}

void Window::resize(int width, int height) { SDL_SetWindowSize(window_, width, height); }

void Window::setTitle(const std::string& title) { SDL_SetWindowTitle(window_, title.c_str()); }

}  // namespace phong::view
