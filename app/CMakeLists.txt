add_subdirectory(report)
add_library(inswb_app
  src/align_command.cpp
  src/noise_io.cpp
  src/align_output.cpp
  src/allan_command.cpp
  src/allan_output.cpp
  src/apply_command.cpp
  src/calibration_io.cpp
  src/calibrate_command.cpp
  src/gyro_command.cpp
  src/gyro_output.cpp
  src/history.cpp
  src/history_command.cpp
  src/history_sqlite.cpp
  src/interrupt.cpp
  src/cli.cpp
  src/digest.cpp
  src/input_options.cpp
  src/inspect_command.cpp
  src/json_io.cpp
  src/junit.cpp
  src/profile_yaml.cpp
  src/report_command.cpp
  src/run_command.cpp
  src/scenario_yaml.cpp
  src/session_yaml.cpp
  src/simulate_command.cpp
  src/strict_yaml.cpp
  src/table_plan_yaml.cpp)
add_library(inswb::app ALIAS inswb_app)
target_include_directories(inswb_app PUBLIC include PRIVATE src)
target_compile_definitions(inswb_app PRIVATE INSWB_VERSION="${PROJECT_VERSION}" INSWB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(inswb_app
  PUBLIC inswb::report inswb::align inswb::calib inswb::devices inswb::rotation_table nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp CLI11::CLI11 OpenSSL::Crypto SQLite::SQLite3 inswb_warnings)

add_executable(inswb src/main.cpp report/src/glew_override.cpp)   # the override must live in the executable
target_link_libraries(inswb PRIVATE inswb::app Ceres::ceres inswb_warnings)   # glog comes with Ceres
