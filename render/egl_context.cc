#include "render/egl_context.h"

#include <cstring>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include "core/input_error.h"
#include "render/render_error.h"

namespace ihm::render {
namespace {

constexpr const char* kInstallHint =
    "install Mesa's EGL (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri), or on an NVIDIA machine "
    "the "
    "driver's EGL (libnvidia-egl), and retry with --gl-platform auto";

bool HasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + n, name)) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error " + std::to_string(error);
  }
}

// A hardware device's display: the Mesa software device glvnd also lists is skipped, since the
// surfaceless platform already gives llvmpipe. Null (and *why set) when there is none.
EGLDisplay DeviceDisplay(const char* client_extensions, std::string* why) {
  if (!HasExtension(client_extensions, "EGL_EXT_platform_device") ||
      !HasExtension(client_extensions, "EGL_EXT_device_enumeration")) {
    *why = "EGL device platform: this libEGL has no EGL_EXT_platform_device";
    return EGL_NO_DISPLAY;
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (query_devices == nullptr || query_string == nullptr || platform_display == nullptr) {
    *why = "EGL device platform: eglQueryDevicesEXT is missing";
    return EGL_NO_DISPLAY;
  }
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count) || count <= 0) {
    *why = "EGL device platform: no EGL devices";
    return EGL_NO_DISPLAY;
  }
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  query_devices(count, devices.data(), &count);
  int software = 0;
  for (EGLint i = 0; i < count; ++i) {
    if (HasExtension(query_string(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software")) {
      ++software;
      continue;
    }
    EGLDisplay display = platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) return display;
  }
  *why = "EGL device platform: no hardware device (" + std::to_string(count) + " listed, " +
         std::to_string(software) + " of them Mesa's software device)";
  return EGL_NO_DISPLAY;
}

EGLDisplay SurfacelessDisplay(const char* client_extensions, std::string* why) {
  if (!HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    *why = "EGL surfaceless platform: this libEGL has no EGL_MESA_platform_surfaceless";
    return EGL_NO_DISPLAY;
  }
  auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platform_display == nullptr) {
    *why = "EGL surfaceless platform: eglGetPlatformDisplayEXT is missing";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay display =
      platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr)) {
    *why = "EGL surfaceless platform: eglInitialize failed (" + EglErrorName(eglGetError()) + ")";
    return EGL_NO_DISPLAY;
  }
  return display;
}

}  // namespace

GlPlatform ParseGlPlatform(const std::string& name, const std::string& where) {
  if (name == "auto") return GlPlatform::kAuto;
  if (name == "device") return GlPlatform::kDevice;
  if (name == "surfaceless") return GlPlatform::kSurfaceless;
  throw InputError(where, "",
                   "unknown platform \"" + name + "\" (expected auto, device or surfaceless)");
}

EglContext::EglContext(GlPlatform platform) {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_extensions == nullptr) {
    throw RenderError("no EGL client extensions (libEGL without EGL_EXT_client_extensions); " +
                      std::string(kInstallHint));
  }
  std::string device_why, surfaceless_why, name;
  EGLDisplay display = EGL_NO_DISPLAY;
  if (platform != GlPlatform::kSurfaceless) {
    display = DeviceDisplay(client_extensions, &device_why);
    name = "device";
  }
  if (display == EGL_NO_DISPLAY && platform != GlPlatform::kDevice) {
    display = SurfacelessDisplay(client_extensions, &surfaceless_why);
    name = "surfaceless";
  }
  if (display == EGL_NO_DISPLAY) {
    std::string why = device_why;
    if (!surfaceless_why.empty()) why += (why.empty() ? "" : "; ") + surfaceless_why;
    throw RenderError("cannot open an EGL display: " + why + "; " + kInstallHint);
  }
  display_ = display;

  auto fail = [&](const std::string& what) {
    const std::string error = EglErrorName(eglGetError());
    display_ = nullptr;
    throw RenderError("EGL " + name + " platform: " + what + " (" + error + "); " + kInstallHint);
  };
  if (!eglBindAPI(EGL_OPENGL_API)) fail("no desktop OpenGL API");
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, config_attributes, &config, 1, &configs) || configs < 1)
    fail("no RGB8 + depth-24 config");
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                       3,
                                       EGL_CONTEXT_MINOR_VERSION,
                                       3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) fail("no OpenGL 3.3 core context");
  context_ = context;
  // Surfaceless: every frame goes to a framebuffer object (EGL_KHR_surfaceless_context).
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    context_ = nullptr;
    fail("cannot make the context current without a surface");
  }
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  description_ = name + " (" + (renderer != nullptr ? renderer : "unknown renderer") + ")";
}

EglContext::~EglContext() {
  if (display_ == nullptr) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != nullptr) eglDestroyContext(display_, context_);
  // No eglTerminate: the display is one per platform and process, and terminating it would pull
  // it from under renderers on other threads. The process's exit releases it.
  eglReleaseThread();
}

}  // namespace ihm::render
