// GL error checks and context descriptions (through epoxy; see gl_context.cpp for why apart).
#include <cstdio>
#include <string>

#include <epoxy/gl.h>

#include "shading/gl/gl_context.h"

namespace lw {

namespace {

std::string hex(unsigned value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%04x", value);
  return buffer;
}

}  // namespace

void check_gl(const char* what) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw GlError(std::string(what) + ": GL error " + hex(error));
}

std::string current_gl_description() {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + " / " + (version ? version : "?");
}

}  // namespace lw
