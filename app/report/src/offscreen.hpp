#pragma once
// An OpenGL render window that needs no display (shared/notes/vtk-headless.md, recipe B): a Mesa
// EGL surfaceless context handed to vtkGenericOpenGLRenderWindow. With DISPLAY set, `auto` uses
// stock VTK on X instead. Create one window and reuse it for every figure: a window per figure
// leaks (X client limit, or 7 MB each on EGL).
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>

#include <string>

namespace inswb::report::detail {

/// backend: "auto", "egl" or "x". Throws std::runtime_error when no context can be made.
vtkSmartPointer<vtkRenderWindow> make_offscreen_window(int width, int height, const std::string& backend);

}  // namespace inswb::report::detail
