find_package(Threads REQUIRED)
add_library(inswb_devices
  src/atomic_file.cpp
  src/binary_log.cpp
  src/calibration.cpp
  src/cancel.cpp
  src/csv_body.cpp
  src/csv_reader.cpp
  src/det_math.cpp
  src/error.cpp
  src/error_model.cpp
  src/frames.cpp
  src/imu_log.cpp
  src/inspect.cpp
  src/inspect_rest.cpp
  src/inspect_timing.cpp
  src/log_writer.cpp
  src/mapped_log.cpp
  src/motion.cpp
  src/novatel.cpp
  src/novatel_reader.cpp
  src/novatel_records.cpp
  src/options.cpp
  src/parallel.cpp
  src/simulator.cpp
  src/psins_reader.cpp
  src/read_imu_log.cpp
  src/rosbag_check.cpp
  src/rosbag_reader.cpp
  src/reference_io.cpp
  src/site.cpp
  src/site_source.cpp
  src/text_scan.cpp
  src/whitespace_readers.cpp)
add_library(inswb::devices ALIAS inswb_devices)
target_include_directories(inswb_devices PUBLIC include PRIVATE src)
target_link_libraries(inswb_devices
  PUBLIC Eigen3::Eigen
  PRIVATE inswb::geographiclib inswb::rosbag ZLIB::ZLIB FastFloat::fast_float Threads::Threads inswb_warnings)
