cmake_minimum_required(VERSION 3.22)            # Debian 12 ships 3.25
project(inswb VERSION 0.1.0 LANGUAGES C CXX)    # VTK's config needs C

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)                   # -std=c++17: no FMA contraction, see docs/simulator.md
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(INSWB_BUILD_TESTS "Build unit tests" ON)
option(INSWB_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)
option(INSWB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INSWB_FUZZ "Build the libFuzzer targets (tests/fuzz; needs clang)" OFF)
# Portable by default: the hot Allan loops carry AVX2/AVX-512 clones picked at load time.
# INSWB_NATIVE builds everything for this machine's CPU only (-march=native).
option(INSWB_VECTOR_DISPATCH "Runtime-dispatched AVX2/AVX-512 clones of the Allan loops" ON)
option(INSWB_NATIVE "Build for this machine's CPU only (-march=native; the binary is not portable)" OFF)
if(INSWB_NATIVE)
  add_compile_options(-march=native)
endif()
if(INSWB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(INSWB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "INSWB_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)   # coverage in the libraries the targets call
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(ZLIB REQUIRED)
find_package(FastFloat REQUIRED)                # Debian's libfast-float-dev: decimal parsing of text logs
find_package(SQLite3 REQUIRED)                  # the units' history (app/) and rosbag2 bags, libsqlite3-dev
# ROS 2 storages (devices/src/formats/ros2): MCAP chunks and rosbag2 file compression. Debian's
# liblz4-dev and libzstd-dev ship pkg-config files only.
find_package(fastcdr REQUIRED)                  # CDR of ROS 2 messages: eProsima's, as rmw_fastrtps, libfastcdr-dev
find_package(PkgConfig REQUIRED)
pkg_check_modules(inswb_lz4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(inswb_zstd REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(inswb_deflate REQUIRED IMPORTED_TARGET libdeflate)  # MCAP's CRC-32, PCLMUL-folded
pkg_check_modules(inswb_libpq REQUIRED IMPORTED_TARGET libpq)         # the PostgreSQL history (docs/history.md)
find_package(VTK 9.1 REQUIRED COMPONENTS       # linked by app/report only
  ChartsCore CommonCore CommonDataModel RenderingContext2D RenderingContextOpenGL2
  RenderingCore RenderingOpenGL2 RenderingFreeType IOImage)

# Debian's GeographicLib ships only a Find module (share/cmake/geographiclib): wrap it once.
foreach(prefix IN LISTS CMAKE_SYSTEM_PREFIX_PATH)
  list(APPEND CMAKE_MODULE_PATH "${prefix}/share/cmake/geographiclib")
endforeach()
find_package(GeographicLib REQUIRED)
add_library(inswb_geographiclib INTERFACE)
target_include_directories(inswb_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(inswb_geographiclib INTERFACE ${GeographicLib_LIBRARIES})
add_library(inswb::geographiclib ALIAS inswb_geographiclib)

# ROS 1 bags (devices/src/formats/rosbag_reader.cpp): Debian's rosbag_storage, whose headers reach into
# ROS 2's pluginlib/class_loader/rcpputils/ament_index_cpp include folders (no usable
# pkg-config or CMake config for that chain): found here once.
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
find_path(SENSOR_MSGS_INCLUDE_DIR sensor_msgs/Imu.h REQUIRED)
set(inswb_rosbag_includes ${ROSBAG_INCLUDE_DIR})
foreach(header pluginlib/class_loader.hpp class_loader/class_loader.hpp rcpputils/shared_library.hpp
               rcutils/allocator.h ament_index_cpp/get_package_prefix.hpp)
  get_filename_component(sub ${header} DIRECTORY)
  find_path(inswb_${sub}_dir ${header} PATH_SUFFIXES ${sub} REQUIRED)
  list(APPEND inswb_rosbag_includes ${inswb_${sub}_dir})
endforeach()
set(inswb_rosbag_libs)
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge roslz4 bz2)
  find_library(inswb_${lib}_lib ${lib} REQUIRED)
  list(APPEND inswb_rosbag_libs ${inswb_${lib}_lib})
endforeach()
add_library(inswb_rosbag INTERFACE)
target_include_directories(inswb_rosbag SYSTEM INTERFACE ${inswb_rosbag_includes} ${SENSOR_MSGS_INCLUDE_DIR})
target_link_libraries(inswb_rosbag INTERFACE ${inswb_rosbag_libs})
add_library(inswb::rosbag ALIAS inswb_rosbag)

add_library(inswb_warnings INTERFACE)           # one place for flags
target_compile_options(inswb_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${INSWB_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(devices)
add_subdirectory(rotation_table)
add_subdirectory(calib)
add_subdirectory(align)
add_subdirectory(app)
if(INSWB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(INSWB_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()
