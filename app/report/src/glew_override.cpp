// Linked into the executable, not a library (shared/notes/vtk-headless.md, recipe B): Debian's
// GLEW is the GLX build, whose glewInit() loads every GL entry point and then fails with
// GLEW_ERROR_NO_GLX_DISPLAY (4) under an EGL context. VTK resolves glewInit to this definition;
// it calls the real one and takes 4 for success. Under GLX the real call returns 0 anyway.
#include <dlfcn.h>

extern "C" __attribute__((visibility("default"))) unsigned int glewInit(void) {
  using Fn = unsigned int (*)(void);
  static const Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real) return 1u;
  const unsigned int r = real();
  return r == 4u ? 0u : r;
}
