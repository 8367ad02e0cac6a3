# The VTK report (docs/report.md): a module that `inswb report` loads with dlopen, so that VTK,
# cairo and EGL (79 of the 130 libraries the executable loaded) are loaded only by the command that renders.
# It links no inswb library: InputError, Cancelled and throw_if_cancelled resolve to the loading
# executable's (inswb_loads_report_module in app/CMakeLists.txt), so a Ctrl-C reaches it.
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# report.html inlines dygraphs 2.2 from Debian (docs/report.md "The HTML page").
set(INSWB_DYGRAPHS_DIR /usr/share/javascript/dygraphs CACHE PATH "libjs-dygraphs' folder")
if(NOT EXISTS ${INSWB_DYGRAPHS_DIR}/dygraph.min.js)
  message(FATAL_ERROR "${INSWB_DYGRAPHS_DIR}/dygraph.min.js is missing: run scripts/setup.sh (libjs-dygraphs)")
endif()
set(INSWB_DYGRAPHS_CPP ${CMAKE_CURRENT_BINARY_DIR}/dygraphs_embedded.cpp)
add_custom_command(OUTPUT ${INSWB_DYGRAPHS_CPP}
  COMMAND ${CMAKE_COMMAND} -DJS=${INSWB_DYGRAPHS_DIR}/dygraph.min.js -DCSS=${INSWB_DYGRAPHS_DIR}/dygraph.min.css
          -DOUT=${INSWB_DYGRAPHS_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_dygraphs.cmake
  DEPENDS ${INSWB_DYGRAPHS_DIR}/dygraph.min.js ${INSWB_DYGRAPHS_DIR}/dygraph.min.css embed_dygraphs.cmake
  COMMENT "Embedding dygraphs for report.html")
add_library(inswb_report MODULE src/chart.cpp src/figures.cpp src/offscreen.cpp src/pdf.cpp src/report.cpp src/results.cpp src/thermal_pages.cpp src/thermal_read.cpp src/thermal_figures.cpp
  src/html.cpp src/html_chart.cpp src/envelope.cpp src/verdict_page.cpp src/key_figures.cpp src/appendix.cpp src/sections.cpp ${INSWB_DYGRAPHS_CPP}
  src/module.cpp src/glew_override.cpp)
set_target_properties(inswb_report PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/app"   # beside inswb
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(inswb_report PRIVATE include src
  $<TARGET_PROPERTY:inswb_devices,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:inswb_calib,INTERFACE_INCLUDE_DIRECTORIES>)   # headers only: units, errors, constants
target_link_libraries(inswb_report
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::CAIRO OpenGL::EGL ${CMAKE_DL_LIBS} inswb_warnings
          VTK::ChartsCore VTK::CommonCore VTK::CommonDataModel VTK::RenderingContext2D VTK::RenderingContextOpenGL2
          VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::IOImage)
vtk_module_autoinit(TARGETS inswb_report MODULES VTK::ChartsCore VTK::RenderingContext2D VTK::RenderingContextOpenGL2
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::IOImage)
