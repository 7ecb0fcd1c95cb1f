#include "shading/gl/gl_context.h"

#include <cstdio>
#include <mutex>
#include <utility>

// EGL straight from libEGL (glvnd): epoxy cannot dispatch eglGetPlatformDisplay before a
// display exists, since it decides EGL 1.5 support per display. GL goes through epoxy, in
// gl_check.cpp (epoxy's GL header and EGL's own headers do not mix in one file).
#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace lw {

namespace {

std::string hex(unsigned value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%04x", value);
  return buffer;
}

[[noreturn]] void throw_egl(const char* step) {
  throw GlError(std::string("EGL: ") + step + " failed (EGL error " + hex(unsigned(eglGetError())) +
                "); headless OpenGL 4.5 core needs Mesa's EGL with EGL_MESA_platform_surfaceless");
}

EGLDisplay open_surfaceless_display() {
  // eglGetPlatformDisplay is EGL 1.5; the client extension string says whether the surfaceless
  // platform exists at all, which gives a clearer error than a null display.
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client_extensions || std::string(client_extensions).find("EGL_MESA_platform_surfaceless") == std::string::npos)
    throw GlError("EGL: the client does not offer EGL_MESA_platform_surfaceless (is Mesa's libEGL installed?)");
  EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw_egl("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) throw_egl("eglInitialize");
  return display;
}

EGLConfig choose_config(EGLDisplay display) {
  // The context renders only into FBOs, so the config's own buffers do not matter; asking for
  // a pbuffer-capable OpenGL config is what Mesa's surfaceless platform offers.
  const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                               EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &count) || count < 1) return EGL_NO_CONFIG_KHR;
  return config;
}

}  // namespace

HeadlessGlContext::HeadlessGlContext() {
  EGLDisplay display = open_surfaceless_display();
  display_ = display;
  if (!eglBindAPI(EGL_OPENGL_API)) {
    release();
    throw_egl("eglBindAPI(EGL_OPENGL_API)");
  }
  const EGLConfig config = choose_config(display);
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) {
    release();
    throw_egl("eglCreateContext(OpenGL 4.5 core)");
  }
  context_ = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    release();
    throw_egl("eglMakeCurrent without a surface (EGL_KHR_surfaceless_context)");
  }
}

HeadlessGlContext::~HeadlessGlContext() { release(); }

HeadlessGlContext::HeadlessGlContext(HeadlessGlContext&& other) noexcept
    : display_(std::exchange(other.display_, nullptr)), context_(std::exchange(other.context_, nullptr)) {}

HeadlessGlContext& HeadlessGlContext::operator=(HeadlessGlContext&& other) noexcept {
  if (this != &other) {
    release();
    display_ = std::exchange(other.display_, nullptr);
    context_ = std::exchange(other.context_, nullptr);
  }
  return *this;
}

void HeadlessGlContext::release() noexcept {
  if (!display_) return;
  EGLDisplay display = display_;
  if (context_) {
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context_);
  }
  eglTerminate(display);
  display_ = nullptr;
  context_ = nullptr;
}

void HeadlessGlContext::make_current() const {
  if (!display_ || !context_) throw GlError("EGL: the headless context was moved from or released");
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) throw_egl("eglMakeCurrent");
}

std::string HeadlessGlContext::description() const {
  make_current();
  return current_gl_description();
}

const HeadlessGlContext& shared_headless_context() {
  // Created once; a failure is remembered and rethrown so every caller gets the same message.
  // Deliberately never destroyed: tearing EGL down during static destruction races Mesa's own
  // exit handlers, and the process is ending anyway.
  static std::once_flag once;
  static HeadlessGlContext* context = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    try {
      context = new HeadlessGlContext();
    } catch (const GlError& error) {
      failure = error.what();
    }
  });
  if (!context) throw GlError(failure);
  context->make_current();
  return *context;
}

}  // namespace lw
