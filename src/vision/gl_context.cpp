// Headless OpenGL contexts. EGL is the default: Mesa's surfaceless platform needs no display, no
// window system and no buffer of our own, and the same code reaches a GPU driver where one exists.
// OSMesa renders into client memory with Mesa's software rasteriser only, and is kept as the
// fallback for systems whose EGL has no usable platform.
//
// The backend's library is opened at run time (dlopen), not linked: MuJoCo's GL loader takes its
// entry points from the first GL library it finds loaded in the process (GLX, GL, EGL, then
// OSMesa), so with both linked an OSMesa context would be given EGL's dispatch ("gladLoadGL
// error"). Loading only the chosen one also makes a missing library a message, not a failure to
// start.
#include "visforce/vision/gl_context.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/osmesa.h>

namespace visforce {
// Named, not anonymous: GlContext::Impl holds pointers to its types, and GCC warns of a class whose
// members have internal linkage (-Wsubobject-linkage) once the file is part of a unity batch.
namespace gl_loader {

std::string hex(unsigned v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04x", v);
  return b;
}

// The library of a backend, opened once per process and never closed (MuJoCo keeps its entry
// points). Throws RenderingUnavailable naming the library and the package that brings it.
void* open_library(const char* name, const char* package, const char* other) {
  void* h = dlopen(name, RTLD_NOW | RTLD_GLOBAL);
  if (!h) {
    const char* e = dlerror();
    throw RenderingUnavailable(std::string("no OpenGL context for the rendered camera: cannot load ") + name + " (" +
                               (e ? e : "not found") + "); install " + package + ", or " + other);
  }
  return h;
}

template <typename F>
F symbol(void* library, const char* library_name, const char* name) {
  void* p = dlsym(library, name);
  if (!p) {
    throw RenderingUnavailable(std::string("no OpenGL context for the rendered camera: ") + library_name + " has no " +
                               name);
  }
  return reinterpret_cast<F>(p);
}

// EGL's entry points, from libEGL.so.1 (glvnd, with Mesa's vendor library).
struct EglApi {
  PFNEGLGETPROCADDRESSPROC GetProcAddress;
  PFNEGLGETDISPLAYPROC GetDisplay;
  PFNEGLINITIALIZEPROC Initialize;
  PFNEGLCHOOSECONFIGPROC ChooseConfig;
  PFNEGLBINDAPIPROC BindAPI;
  PFNEGLCREATECONTEXTPROC CreateContext;
  PFNEGLMAKECURRENTPROC MakeCurrent;
  PFNEGLGETCURRENTCONTEXTPROC GetCurrentContext;
  PFNEGLDESTROYCONTEXTPROC DestroyContext;
  PFNEGLGETERRORPROC GetError;
  PFNEGLRELEASETHREADPROC ReleaseThread;

  static const EglApi& get() {
    static const EglApi api = [] {
      const char* n = "libEGL.so.1";
      void* h = open_library(n, "libegl1 and libegl-mesa0", "set VISFORCE_GL=osmesa to render with OSMesa (libosmesa6)");
      EglApi a{};
      a.GetProcAddress = symbol<PFNEGLGETPROCADDRESSPROC>(h, n, "eglGetProcAddress");
      a.GetDisplay = symbol<PFNEGLGETDISPLAYPROC>(h, n, "eglGetDisplay");
      a.Initialize = symbol<PFNEGLINITIALIZEPROC>(h, n, "eglInitialize");
      a.ChooseConfig = symbol<PFNEGLCHOOSECONFIGPROC>(h, n, "eglChooseConfig");
      a.BindAPI = symbol<PFNEGLBINDAPIPROC>(h, n, "eglBindAPI");
      a.CreateContext = symbol<PFNEGLCREATECONTEXTPROC>(h, n, "eglCreateContext");
      a.MakeCurrent = symbol<PFNEGLMAKECURRENTPROC>(h, n, "eglMakeCurrent");
      a.GetCurrentContext = symbol<PFNEGLGETCURRENTCONTEXTPROC>(h, n, "eglGetCurrentContext");
      a.DestroyContext = symbol<PFNEGLDESTROYCONTEXTPROC>(h, n, "eglDestroyContext");
      a.GetError = symbol<PFNEGLGETERRORPROC>(h, n, "eglGetError");
      a.ReleaseThread = symbol<PFNEGLRELEASETHREADPROC>(h, n, "eglReleaseThread");
      return a;
    }();
    return api;
  }
};

// OSMesa's, from libOSMesa.so.8 (Mesa's off-screen library).
struct OsmesaApi {
  using CreateContextAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
  using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using GetCurrentContextFn = OSMesaContext (*)();
  using DestroyContextFn = void (*)(OSMesaContext);
  using GetProcAddressFn = OSMESAproc (*)(const char*);
  CreateContextAttribsFn CreateContextAttribs;
  MakeCurrentFn MakeCurrent;
  GetCurrentContextFn GetCurrentContext;
  DestroyContextFn DestroyContext;
  GetProcAddressFn GetProcAddress;

  static const OsmesaApi& get() {
    static const OsmesaApi api = [] {
      const char* n = "libOSMesa.so.8";
      void* h = open_library(n, "libosmesa6", "unset VISFORCE_GL to render with EGL");
      OsmesaApi a{};
      a.CreateContextAttribs = symbol<CreateContextAttribsFn>(h, n, "OSMesaCreateContextAttribs");
      a.MakeCurrent = symbol<MakeCurrentFn>(h, n, "OSMesaMakeCurrent");
      a.GetCurrentContext = symbol<GetCurrentContextFn>(h, n, "OSMesaGetCurrentContext");
      a.DestroyContext = symbol<DestroyContextFn>(h, n, "OSMesaDestroyContext");
      a.GetProcAddress = symbol<GetProcAddressFn>(h, n, "OSMesaGetProcAddress");
      return a;
    }();
    return api;
  }
};

[[noreturn]] void egl_failed(const std::string& what) {
  throw RenderingUnavailable("no OpenGL context for the rendered camera: EGL (Mesa, libEGL.so.1): " + what + " (EGL error " +
                             hex(static_cast<unsigned>(EglApi::get().GetError())) +
                             "); install libegl-mesa0, or set VISFORCE_GL=osmesa to render with OSMesa "
                             "(libosmesa6)");
}

// MuJoCo's GL loader binds the GL entry points of the first context it sees, once per process: a
// context of the other backend would then call into the wrong library (measured: "Default
// framebuffer is not complete" from an OSMesa context made after an EGL one). -1: none yet.
std::atomic<int> g_process_backend{-1};

}  // namespace gl_loader

using namespace gl_loader;

GlBackend gl_backend_from_environment() {
  const char* v = std::getenv("VISFORCE_GL");
  if (!v || !*v) return GlBackend::egl;
  const std::string s = v;
  if (s == "egl") return GlBackend::egl;
  if (s == "osmesa") return GlBackend::osmesa;
  throw RenderingUnavailable("VISFORCE_GL = " + s + ": must be egl or osmesa (unset: egl)");
}

const char* to_string(GlBackend b) { return b == GlBackend::egl ? "egl" : "osmesa"; }

struct GlContext::Impl {
  GlBackend backend;
  const EglApi* egl_api = nullptr;
  const OsmesaApi* osmesa_api = nullptr;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext egl = EGL_NO_CONTEXT;
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's default framebuffer; MuJoCo renders offscreen
  int width = 0, height = 0;
  std::string renderer;

  void make_egl() {
    egl_api = &EglApi::get();
    // The surfaceless platform first (no display at all), then whatever EGL picks by default.
    const auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(egl_api->GetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display) display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) display = egl_api->GetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY) egl_failed("no display: neither Mesa's surfaceless platform nor a default one");
    EGLint major = 0, minor = 0;
    if (!egl_api->Initialize(display, &major, &minor)) {
      display = EGL_NO_DISPLAY;
      egl_failed("eglInitialize failed on the surfaceless platform");
    }
    const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                 EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!egl_api->ChooseConfig(display, attributes, &config, 1, &n) || n < 1) {
      egl_failed("no configuration with 8-bit RGBA, a 24-bit depth buffer and desktop OpenGL");
    }
    if (!egl_api->BindAPI(EGL_OPENGL_API)) egl_failed("egl_api->BindAPI(EGL_OPENGL_API) failed");
    egl = egl_api->CreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (egl == EGL_NO_CONTEXT) egl_failed("eglCreateContext failed");
    if (!egl_api->MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl)) {
      egl_failed("eglMakeCurrent without a surface failed (EGL_KHR_surfaceless_context missing?)");
    }
  }

  void make_osmesa() {
    osmesa_api = &OsmesaApi::get();
    // A compatibility profile: MuJoCo 2.2's renderer uses the fixed-function pipeline.
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                              OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    osmesa = osmesa_api->CreateContextAttribs(attributes, nullptr);
    if (!osmesa) {
      throw RenderingUnavailable(
          "no OpenGL context for the rendered camera: OSMesa (libOSMesa.so.8): OSMesaCreateContextAttribs failed; "
          "install libosmesa6, or unset VISFORCE_GL to use EGL");
    }
    buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (!osmesa_api->MakeCurrent(osmesa, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw RenderingUnavailable("no OpenGL context for the rendered camera: OSMesa: OSMesaMakeCurrent failed for " +
                                 std::to_string(width) + " x " + std::to_string(height));
    }
  }

  void current() noexcept {
    if (backend == GlBackend::egl) {
      if (egl_api->GetCurrentContext() != egl) egl_api->MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl);
    } else if (osmesa_api->GetCurrentContext() != osmesa) {
      osmesa_api->MakeCurrent(osmesa, buffer.data(), GL_UNSIGNED_BYTE, width, height);
    }
  }

  ~Impl() {
    if (egl != EGL_NO_CONTEXT) {
      if (egl_api->GetCurrentContext() == egl) egl_api->MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      egl_api->DestroyContext(display, egl);
      // The thread's own EGL state, freed now rather than by its exit handlers: a sweep's worker
      // threads outlive their runs, and those handlers freed it twice at process exit.
      egl_api->ReleaseThread();
    }
    // The display is not terminated: EGL displays are shared by every context of the process.
    if (osmesa) osmesa_api->DestroyContext(osmesa);
  }
};

GlContext::GlContext(GlBackend backend, int width, int height) : impl_(std::make_unique<Impl>()) {
  const int wanted = static_cast<int>(backend);
  const auto refuse = [&](int other) {
    throw RenderingUnavailable(std::string("no OpenGL context for the rendered camera: this process already renders "
                                           "with ") + to_string(static_cast<GlBackend>(other)) + ", not " +
                               to_string(backend) + ": MuJoCo binds one GL backend per process");
  };
  if (const int other = g_process_backend.load(); other >= 0 && other != wanted) refuse(other);
  impl_->backend = backend;
  impl_->width = width;
  impl_->height = height;
  if (backend == GlBackend::egl) {
    impl_->make_egl();
  } else {
    impl_->make_osmesa();
  }
  // Through the backend's own loader: OSMesa's GL and the EGL vendor's are different libraries.
  using GetString = const GLubyte* (*)(GLenum);
  const auto get_string = backend == GlBackend::egl
                              ? reinterpret_cast<GetString>(impl_->egl_api->GetProcAddress("glGetString"))
                              : reinterpret_cast<GetString>(impl_->osmesa_api->GetProcAddress("glGetString"));
  const auto* r = get_string ? reinterpret_cast<const char*>(get_string(GL_RENDERER)) : nullptr;
  impl_->renderer = r ? r : "unknown";
  // Claimed once a context exists, so that a backend that cannot be made does not bar the other.
  int expected = -1;
  if (!g_process_backend.compare_exchange_strong(expected, wanted) && expected != wanted) refuse(expected);
}

GlContext::~GlContext() = default;

GlBackend GlContext::backend() const { return impl_->backend; }
void GlContext::make_current() noexcept { impl_->current(); }
const std::string& GlContext::renderer() const { return impl_->renderer; }

}  // namespace visforce
