// OpenGL 3.3 core entry points, linked directly from libOpenGL (GLVND): no loader is needed,
// and the same entry points serve an EGL context and a GLFW (GLX) window alike.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <string>

namespace curvify::gl {

// Throws Error("OpenGL error 0x0505 (out of memory) after <what>") when glGetError reports one.
void check(const char* what);

}  // namespace curvify::gl
