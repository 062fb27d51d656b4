// A headless OpenGL 3.3 core context through EGL, without any surface: the renderer draws into
// framebuffer objects. Platforms tried in order: Mesa surfaceless (llvmpipe and GPUs alike),
// EGL devices (NVIDIA), then the default display.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "curvify/render.h"
#include "gl.h"

namespace curvify {

namespace gl {
void check(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  const char* name = e == GL_INVALID_ENUM                    ? "invalid enum"
                     : e == GL_INVALID_VALUE                 ? "invalid value"
                     : e == GL_INVALID_OPERATION             ? "invalid operation"
                     : e == GL_OUT_OF_MEMORY                 ? "out of memory"
                     : e == GL_INVALID_FRAMEBUFFER_OPERATION ? "invalid framebuffer operation"
                                                             : "unknown";
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(e));
  throw Error(std::string("OpenGL error ") + code + " (" + name + ") after " + what);
}
}  // namespace gl

namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

}  // namespace

struct HeadlessContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string platform;
};

HeadlessContext::HeadlessContext() : impl_(std::make_unique<Impl>()) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  std::string tried;

  // Each candidate display, initialized; the first that gives a core 3.3 context wins.
  struct Candidate {
    EGLDisplay display;
    std::string name;
  };
  std::vector<Candidate> candidates;
  if (get_platform_display && has_extension(client, "EGL_MESA_platform_surfaceless"))
    candidates.push_back(
        {get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
         "surfaceless"});
  if (get_platform_display && has_extension(client, "EGL_EXT_platform_device")) {
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[8];
    EGLint count = 0;
    if (query_devices && query_devices(8, devices, &count))
      for (EGLint i = 0; i < count; ++i)
        candidates.push_back({get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                              "device " + std::to_string(i)});
  }
  candidates.push_back({eglGetDisplay(EGL_DEFAULT_DISPLAY), "default display"});

  for (const Candidate& c : candidates) {
    if (!tried.empty()) tried += ", ";
    tried += c.name;
    if (c.display == EGL_NO_DISPLAY) {
      tried += ": no display";
      continue;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      tried += ": eglInitialize failed";
      continue;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      tried += ": no desktop OpenGL";
      eglTerminate(c.display);
      continue;
    }
    // A config is only needed where EGL_KHR_no_config_context is missing.
    EGLConfig config = nullptr;
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint config_count = 0;
    const bool no_config =
        has_extension(eglQueryString(c.display, EGL_EXTENSIONS), "EGL_KHR_no_config_context");
    if (!no_config) eglChooseConfig(c.display, config_attributes, &config, 1, &config_count);
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    EGLContext context = eglCreateContext(c.display, no_config ? EGL_NO_CONFIG_KHR : config,
                                          EGL_NO_CONTEXT, context_attributes);
    if (context == EGL_NO_CONTEXT) {
      tried += ": no OpenGL 3.3 core context";
      eglTerminate(c.display);
      continue;
    }
    if (!eglMakeCurrent(c.display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      tried += ": cannot make a context current without a surface";
      eglDestroyContext(c.display, context);
      eglTerminate(c.display);
      continue;
    }
    impl_->display = c.display;
    impl_->context = context;
    impl_->platform = c.name;
    return;
  }
  throw Error("no OpenGL 3.3 core context through EGL (tried " + tried + ")");
}

HeadlessContext::~HeadlessContext() {
  if (impl_->display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(impl_->display, impl_->context);
  // No eglTerminate: the display is process-wide and may serve another context.
}

std::string HeadlessContext::description() const {
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + " | " + str(GL_VERSION) + " | " + impl_->platform;
}

}  // namespace curvify
