#pragma once
#include <stdexcept>
#include <string>

namespace ihm::render {

// The machine cannot render (no EGL display, no GL 3.3 context, an encoder missing): what failed
// and what to install. Bad input (a file, a flag) is core's InputError instead.
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ihm::render
