# The result files (DESIGN "Command line and files"): each file's writer and its typed reader side
# by side, the JSON helpers and the content hashes. Everything in app/ that reads a result file
# reads it through here.
add_library(inswb_results
  src/align_output.cpp
  src/allan_output.cpp
  src/calibration_io.cpp
  src/digest.cpp
  src/export_formats.cpp
  src/export_read.cpp
  src/gyro_output.cpp
  src/history_json.cpp
  src/json_io.cpp
  src/noise_io.cpp
  src/text.cpp
  src/thermal_io.cpp)
add_library(inswb::results ALIAS inswb_results)
target_include_directories(inswb_results PUBLIC include)
target_compile_definitions(inswb_results PRIVATE INSWB_VERSION="${PROJECT_VERSION}")
target_link_libraries(inswb_results
  PUBLIC inswb::align inswb::calib inswb::devices nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto inswb_warnings)
