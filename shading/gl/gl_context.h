#pragma once
// OpenGL contexts for the GL path. Headless rendering uses EGL on Mesa's surfaceless platform
// (no display, no pbuffer: the context renders into framebuffer objects), so it runs on a
// server with no GPU and no X; the window path (apps/preview.cpp) uses GLFW instead. Either
// way GL functions come through libepoxy, which resolves them for whichever context is current.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lw {

// The GL path could not do what was asked (no EGL display, no 4.5 core context, a shader that
// does not compile, an incomplete framebuffer). The message says which step failed and why.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An OpenGL 4.5 core context with no surface. Move-only; the destructor releases the context
// and terminates the display. make_current() binds it to the calling thread.
class HeadlessGlContext {
 public:
  HeadlessGlContext();  // throws GlError naming the EGL step that failed
  ~HeadlessGlContext();
  HeadlessGlContext(HeadlessGlContext&& other) noexcept;
  HeadlessGlContext& operator=(HeadlessGlContext&& other) noexcept;
  HeadlessGlContext(const HeadlessGlContext&) = delete;
  HeadlessGlContext& operator=(const HeadlessGlContext&) = delete;

  void make_current() const;
  // "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6", for logs and reports.
  std::string description() const;

 private:
  void release() noexcept;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

// The process-wide headless context, created on first use and made current on the calling
// thread every call (creating one costs tens of milliseconds on llvmpipe; render_gl reuses it).
const HeadlessGlContext& shared_headless_context();

// Throws GlError("<what>: GL error 0x...") if the GL error flag is set; clears it.
void check_gl(const char* what);

// GL_RENDERER and GL_VERSION of the current context.
std::string current_gl_description();

// Compiles one shader stage (GLenum `stage`) of the current context; returns its GLuint. Throws
// GlError "GL: the <name> shader does not compile: <the driver's log>".
std::uint32_t compile_gl_shader(std::uint32_t stage, const char* source, const char* name);

}  // namespace lw
