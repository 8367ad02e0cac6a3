add_subdirectory(results)
add_subdirectory(session)
add_subdirectory(report)
add_library(inswb_app
  src/align_command.cpp
  src/allan_command.cpp
  src/apply_command.cpp
  src/calibrate_command.cpp
  src/export_command.cpp
  src/thermal_command.cpp
  src/gyro_command.cpp
  src/history_command.cpp
  src/interrupt.cpp
  src/cli.cpp
  src/input_options.cpp
  src/inspect_command.cpp
  src/profile_yaml.cpp
  src/report_command.cpp
  src/report_module.cpp
  src/run_command.cpp
  src/scenario_yaml.cpp
  src/scenario_thermal_yaml.cpp
  src/session_yaml.cpp
  src/session_exports_yaml.cpp
  src/session_thermal_yaml.cpp
  src/simulate_command.cpp
  src/strict_yaml.cpp
  src/table_plan_yaml.cpp)
add_library(inswb::app ALIAS inswb_app)
target_include_directories(inswb_app PUBLIC include PRIVATE src report/include)   # the module's interface only
target_compile_definitions(inswb_app PRIVATE INSWB_VERSION="${PROJECT_VERSION}" INSWB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INSWB_REPORT_MODULE="$<TARGET_FILE:inswb_report>")
target_link_libraries(inswb_app
  PUBLIC inswb::session inswb::results inswb::align inswb::calib inswb::devices inswb::rotation_table nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp CLI11::CLI11 ${CMAKE_DL_LIBS} inswb_warnings)

# An executable that runs `inswb report` exports inswb's symbols to the report module, which
# links none of them: one InputError type, one Cancelled, one cancel flag for both.
function(inswb_loads_report_module target)
  target_link_options(${target} PRIVATE "LINKER:--export-dynamic-symbol=_ZN5inswb*" "LINKER:--export-dynamic-symbol=_ZT[ISV]N5inswb*")
  add_dependencies(${target} inswb_report)
endfunction()

add_executable(inswb src/main.cpp)
target_link_libraries(inswb PRIVATE inswb::app Ceres::ceres inswb_warnings)   # glog comes with Ceres
inswb_loads_report_module(inswb)
