find_package(GTest REQUIRED)
include(GoogleTest)

add_library(inswb_testsupport STATIC support/shared_data.cpp support/allan_reference.cpp support/pg_server.cpp)
add_library(inswb::testsupport ALIAS inswb_testsupport)
target_include_directories(inswb_testsupport PUBLIC support)
target_link_libraries(inswb_testsupport PUBLIC inswb::devices GTest::gtest PRIVATE PkgConfig::inswb_libpq inswb_warnings)
target_compile_definitions(inswb_testsupport PUBLIC
  INSWB_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  INSWB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

function(inswb_add_test name)                   # cf. Ceres' CERES_TEST macro
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE inswb::testsupport GTest::gmock_main inswb_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

inswb_add_test(test_devices
  devices/test_frames.cpp
  devices/test_csv_chunks.cpp
  devices/test_rank_select.cpp
  devices/test_site.cpp
  devices/test_error_model.cpp
  devices/test_calibration.cpp
  devices/test_det_math.cpp
  devices/test_simulator.cpp
  devices/test_readers.cpp
  devices/test_writers.cpp
  devices/test_inspect.cpp
  devices/test_novatel.cpp
  devices/test_rosbag.cpp
  devices/test_mcap.cpp
  devices/test_rosbag2.cpp
  devices/test_ros2.cpp
  devices/test_input_units.cpp
  devices/test_input_resolution.cpp
  devices/test_sim_thermal.cpp
  devices/test_temperature_io.cpp
)
# The ROS 2 storages' tests reach their private interface (devices/src/formats/ros2).
target_include_directories(test_devices PRIVATE ${PROJECT_SOURCE_DIR}/devices/src)
target_link_libraries(test_devices PRIVATE inswb::devices inswb::geographiclib)

inswb_add_test(test_rotation_table rotation_table/test_table.cpp)
target_link_libraries(test_rotation_table PRIVATE inswb::rotation_table)

inswb_add_test(test_app app/test_calibration_io.cpp app/test_digest.cpp app/test_session_cli.cpp app/test_cli.cpp app/test_allan_cli.cpp app/test_align_cli.cpp app/test_gyro_cli.cpp app/test_report_cli.cpp app/test_bad_input.cpp app/test_formats_cli.cpp app/test_hostile_session.cpp app/test_hostile_history_report.cpp app/test_session_run.cpp app/test_result_files.cpp app/test_report_thermal.cpp app/test_session_thermal.cpp app/test_thermal_cli.cpp app/test_thermal_scenario.cpp app/test_export.cpp app/test_export_cli.cpp app/test_report_html.cpp app/test_demo_unit.cpp app/test_session_exports.cpp)
target_link_libraries(test_app PRIVATE inswb::app)
inswb_loads_report_module(test_app)   # renders in-process
# The HTML page's unit tests call HtmlDocument directly: its sources (hidden in the module, so the
# two copies never meet) and the embedded dygraphs.
target_sources(test_app PRIVATE ${PROJECT_SOURCE_DIR}/app/report/src/html.cpp ${PROJECT_SOURCE_DIR}/app/report/src/html_chart.cpp ${PROJECT_SOURCE_DIR}/app/report/src/envelope.cpp
  ${CMAKE_BINARY_DIR}/app/report/dygraphs_embedded.cpp)
set_source_files_properties(${CMAKE_BINARY_DIR}/app/report/dygraphs_embedded.cpp PROPERTIES GENERATED TRUE)
target_include_directories(test_app PRIVATE ${PROJECT_SOURCE_DIR}/app/report/src)
target_include_directories(test_app SYSTEM PRIVATE $<TARGET_PROPERTY:VTK::RenderingCore,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(test_app PRIVATE INSWB_EXE="$<TARGET_FILE:inswb>")   # the tests that run real, concurrent processes

# The executable itself, as a user runs it (GeographicLib's tool-test style).
add_test(NAME cli.version COMMAND inswb --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^inswb ${PROJECT_VERSION}")
# VTK, cairo and EGL come with the report module only (app/report): every other command starts
# without loading them.
add_test(NAME cli.starts_without_vtk
  COMMAND sh -c "! ldd \"$1\" | grep -E 'libvtk|libcairo|libEGL'" sh $<TARGET_FILE:inswb>)
add_test(NAME cli.unknown_subcommand COMMAND inswb frobnicate)
set_tests_properties(cli.unknown_subcommand PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.demo_scenario_simulates
  COMMAND inswb simulate ${PROJECT_SOURCE_DIR}/datasets/demo/imu500_static.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/cli_demo)
set_tests_properties(cli.demo_scenario_simulates PROPERTIES PASS_REGULAR_EXPRESSION "simulated 360000 samples")

inswb_add_test(test_calib calib/reference_data.cpp calib/test_allan_reference.cpp calib/test_allan_kernels.cpp calib/test_noise_fit.cpp calib/test_accel_calibration.cpp calib/test_gyro_calibration.cpp calib/test_gyro_stage.cpp calib/test_allan_motion.cpp calib/test_fit_covariance.cpp calib/test_thermal.cpp calib/test_thermal_ramp.cpp)
target_link_libraries(test_calib PRIVATE inswb::calib ZLIB::ZLIB)

# The history stores against both backends. PostgreSQL: a throwaway cluster on loopback that ctest
# starts before these tests and stops after them, also when they fail (tests/support/pg_cluster.sh).
add_test(NAME pg.start COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/pg_cluster.sh start ${CMAKE_CURRENT_BINARY_DIR}/pg)
set_tests_properties(pg.start PROPERTIES FIXTURES_SETUP pg)
add_test(NAME pg.stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/pg_cluster.sh stop ${CMAKE_CURRENT_BINARY_DIR}/pg)
set_tests_properties(pg.stop PROPERTIES FIXTURES_CLEANUP pg)
add_executable(test_history history/test_history_store.cpp history/test_history_server_cli.cpp history/test_history_offline.cpp history/test_pg_support.cpp)
target_include_directories(test_history PRIVATE ${PROJECT_SOURCE_DIR}/app/src)   # the in-process stage runner and session parser
target_link_libraries(test_history PRIVATE inswb::testsupport inswb::app GTest::gmock_main PkgConfig::inswb_libpq SQLite::SQLite3 inswb_warnings)
target_compile_definitions(test_history PRIVATE INSWB_EXE="$<TARGET_FILE:inswb>"
  INSWB_PG_CLUSTER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/support/pg_cluster.sh")
gtest_discover_tests(test_history DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED pg
  ENVIRONMENT "INSWB_TEST_PG_DIR=${CMAKE_CURRENT_BINARY_DIR}/pg")

# Benchmarks: built by `cmake --build build --target inswb_bench`, run by tests/bench/run_allan_bench.sh.
add_executable(inswb_bench EXCLUDE_FROM_ALL bench/allan_bench.cpp)
target_link_libraries(inswb_bench PRIVATE inswb::app inswb::calib Ceres::ceres inswb_warnings)
find_package(benchmark REQUIRED)
add_executable(inswb_align_bench EXCLUDE_FROM_ALL bench/align_bench.cpp)
target_link_libraries(inswb_align_bench PRIVATE inswb::align benchmark::benchmark inswb_warnings)
# Recording into the history from 8 writers, SQLite and PostgreSQL side by side (tests/bench/run_history_bench.sh).
add_executable(inswb_history_bench EXCLUDE_FROM_ALL bench/history_bench.cpp)
target_link_libraries(inswb_history_bench PRIVATE inswb::app benchmark::benchmark inswb_warnings)
add_test(NAME cli.allan_ctrl_c_leaves_nothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/interrupt_test.sh $<TARGET_FILE:inswb> ${CMAKE_CURRENT_BINARY_DIR}/interrupt_work)

inswb_add_test(test_align align/test_coarse.cpp align/test_evaluation.cpp align/test_feasibility.cpp align/test_fine.cpp align/test_inertial_coarse.cpp align/test_preprocess.cpp align/test_preprocess_kernels.cpp align/test_noise_estimate.cpp align/test_model.cpp align/test_static_alignment.cpp align/test_grade_rate.cpp)
target_link_libraries(test_align PRIVATE inswb::align inswb::calib)   # calib: the history's repeatability in one test

# The README's demo command as a user runs it (`inswb demo`), into the build tree.
add_test(NAME cli.demo COMMAND inswb demo -o ${CMAKE_CURRENT_BINARY_DIR}/demo_out --force --db ${CMAKE_CURRENT_BINARY_DIR}/demo_history.sqlite)
set_tests_properties(cli.demo PROPERTIES PASS_REGULAR_EXPRESSION "session DEMO-001: ok")

# The sources stay as clang-format writes them (.clang-format: Google style, 120 columns).
find_program(INSWB_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(INSWB_CLANG_FORMAT)
  add_test(NAME style.clang_format COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/style/check_format.sh ${INSWB_CLANG_FORMAT} ${PROJECT_SOURCE_DIR})
else()
  message(WARNING "clang-format not found: the style.clang_format test is left out (scripts/setup.sh installs it)")
endif()
