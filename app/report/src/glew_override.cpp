// Recipe B of shared/notes/vtk-headless.md: Debian's GLEW is the GLX build, whose glewInit()
// loads every GL entry point and then fails with GLEW_ERROR_NO_GLX_DISPLAY (4) under an EGL
// context. VTK resolves glewInit to this definition; it calls the real one and takes 4 for
// success. Under GLX the real call returns 0 anyway. The note keeps it in the executable; here it
// is in the dlopen'd report module, which comes before its own dependencies (libGLEW among them)
// in their lookup scope, so it wins there too as long as no executable defines glewInit.
#include <dlfcn.h>

extern "C" __attribute__((visibility("default"))) unsigned int glewInit(void) {
  using Fn = unsigned int (*)(void);
  static const Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real) return 1u;
  const unsigned int r = real();
  return r == 4u ? 0u : r;
}
