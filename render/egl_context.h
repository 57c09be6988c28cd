#pragma once
// An offscreen OpenGL 3.3 core context through EGL, with no display server.
#include <memory>
#include <string>

namespace ihm::render {

// auto: a hardware EGL device (NVIDIA and the like) when there is one, else Mesa's surfaceless
// platform (llvmpipe on the CPU). device / surfaceless force one of them.
enum class GlPlatform { kAuto, kDevice, kSurfaceless };
// "auto", "device" or "surfaceless"; throws InputError naming `where` for another name.
GlPlatform ParseGlPlatform(const std::string& name, const std::string& where);

// Owns an EGL context, current on the creating thread: draw on that thread only. Renderers on
// other threads each make their own. Not copyable.
class EglContext {
 public:
  // Throws RenderError naming the platform that failed and what to install.
  explicit EglContext(GlPlatform platform = GlPlatform::kAuto);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // E.g. "surfaceless (Mesa/X.org llvmpipe (LLVM 15.0.6, 256 bits))".
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

}  // namespace ihm::render
