#pragma once
// A headless OpenGL context for MuJoCo's offscreen renderer: Mesa's EGL on its surfaceless
// platform (the default), or OSMesa. Neither needs a display. VISFORCE_GL=egl|osmesa picks one.
#include <memory>
#include <stdexcept>
#include <string>

#include "visforce/io/machine_lacks.hpp"

namespace visforce {

enum class GlBackend { egl, osmesa };

/// The backend VISFORCE_GL names (unset or empty: egl). Throws RenderingUnavailable for any other
/// value, naming it and the choices.
GlBackend gl_backend_from_environment();
const char* to_string(GlBackend backend);

/// No OpenGL context could be made: the message names what is missing (the library, the EGL
/// platform, the call that failed) and what to install or set. The command line exits with 5.
class RenderingUnavailable : public MachineLacks {
 public:
  using MachineLacks::MachineLacks;
};

/// One context, current on the thread that made it or last called make_current(). A process renders
/// with one backend: MuJoCo's GL loader binds the entry points of the first, so a context of the
/// other backend is refused (RenderingUnavailable).
class GlContext {
 public:
  /// A context whose default framebuffer (OSMesa) or none (EGL, surfaceless) is at least
  /// width × height; MuJoCo renders into its own offscreen framebuffer. Throws RenderingUnavailable.
  GlContext(GlBackend backend, int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  GlBackend backend() const;
  /// Makes the context current on the calling thread (a no-op when it already is).
  void make_current() noexcept;
  /// The renderer's own description, glGetString(GL_RENDERER) (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visforce
