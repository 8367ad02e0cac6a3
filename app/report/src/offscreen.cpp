#include "offscreen.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>

#include <cstdlib>
#include <stdexcept>

namespace inswb::report::detail {
namespace {

// One context for the process: VTK makes it current through the window's events.
struct EglContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;

  EglContext() {
    const auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw std::runtime_error("EGL: eglGetPlatformDisplayEXT is missing (install libegl-mesa0)");
    display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr))
      throw std::runtime_error("EGL: no surfaceless Mesa display (install libegl-mesa0 and libgl1-mesa-dri)");
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: desktop OpenGL is not available");
    const EGLint config_attr[] = {EGL_SURFACE_TYPE,
                                  EGL_PBUFFER_BIT,
                                  EGL_RENDERABLE_TYPE,
                                  EGL_OPENGL_BIT,
                                  EGL_RED_SIZE,
                                  8,
                                  EGL_GREEN_SIZE,
                                  8,
                                  EGL_BLUE_SIZE,
                                  8,
                                  EGL_ALPHA_SIZE,
                                  8,
                                  EGL_DEPTH_SIZE,
                                  24,
                                  EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(display, config_attr, &config, 1, &n) || n < 1)
      throw std::runtime_error("EGL: no RGBA8 pbuffer configuration");
    const EGLint pbuffer[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};  // VTK draws into its own framebuffers
    surface = eglCreatePbufferSurface(display, config, pbuffer);
    const EGLint context_attr[] = {
        EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 2, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attr);
    if (surface == EGL_NO_SURFACE || context == EGL_NO_CONTEXT)
      throw std::runtime_error("EGL: cannot create an OpenGL 3.2 core context");
    eglMakeCurrent(display, surface, surface, context);
  }
};

EglContext& egl() {
  static EglContext c;  // made on first use, lives as long as the process
  return c;
}

void on_window_event(vtkObject*, unsigned long event, void*, void* data) {
  EglContext& c = egl();
  switch (event) {
    case vtkCommand::WindowMakeCurrentEvent:
      eglMakeCurrent(c.display, c.surface, c.surface, c.context);
      break;
    case vtkCommand::WindowIsCurrentEvent:
      *static_cast<bool*>(data) = eglGetCurrentContext() == c.context;
      break;
    case vtkCommand::WindowSupportsOpenGLEvent:
      *static_cast<int*>(data) = 1;
      break;
    case vtkCommand::WindowIsDirectEvent:
      *static_cast<int*>(data) = 1;
      break;
    default:
      break;  // frame: nothing to swap off-screen
  }
}

}  // namespace

vtkSmartPointer<vtkRenderWindow> make_offscreen_window(int width, int height, const std::string& backend) {
  const char* display = std::getenv("DISPLAY");
  if (backend != "auto" && backend != "egl" && backend != "x")
    throw std::runtime_error("--backend must be auto, egl or x");
  if (backend == "x" || (backend == "auto" && display && *display)) {
    auto win = vtkSmartPointer<vtkRenderWindow>::New();
    win->SetOffScreenRendering(1);
    win->SetSize(width, height);
    return win;
  }
  egl();
  auto win = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  vtkNew<vtkCallbackCommand> callback;
  callback->SetCallback(on_window_event);
  for (auto e : {vtkCommand::WindowMakeCurrentEvent, vtkCommand::WindowIsCurrentEvent,
                 vtkCommand::WindowSupportsOpenGLEvent, vtkCommand::WindowIsDirectEvent, vtkCommand::WindowFrameEvent})
    win->AddObserver(e, callback);
  win->SetOffScreenRendering(1);
  win->SetMapped(1);
  win->SetReadyForRendering(true);
  win->SetSize(width, height);
  return win;
}

}  // namespace inswb::report::detail
