#!/usr/bin/env bash
# Installs every Debian 12 package inswb needs to build, test and render reports.
# Non-interactive and idempotent: when everything is present it only checks and returns.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config ccache git ca-certificates
  # numerics and geodesy
  libeigen3-dev libceres-dev libgeographiclib-dev
  # command line, configuration, results
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libssl-dev zlib1g-dev libsqlite3-dev
  # text logs: Lemire's fast_float parses a decimal twice as fast as GCC 12's std::from_chars
  libfast-float-dev
  # ROS 1 bags: Debian's rosbag_storage and sensor_msgs (its headers reach into ROS 2's pluginlib
  # chain: rcpputils, ament_index_cpp); python3-rosbag writes the tests' bags
  librosbag-storage-dev libsensor-msgs-dev librcpputils-dev libament-index-cpp-dev python3-rosbag python3-sensor-msgs
  # ROS 2 bags: MCAP chunks (lz4 frames, zstd) and rosbag2 file compression; CDR through eProsima's
  # Fast-CDR (as ROS 2's default middleware); libdeflate's CRC-32; the zstd tool makes the tests'
  # file-compressed bags
  liblz4-dev libzstd-dev libfastcdr-dev libdeflate-dev zstd
  # tests and benchmarks; clang with its sanitizer and libFuzzer runtime for the robustness build
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  # the style test: the sources stay as clang-format writes them
  clang-format
  # the history tests write what inswb never writes (a NUL or BLOB serial) with the sqlite3 shell
  sqlite3
  # the lab's shared history on PostgreSQL: libpq, its client library
  libpq-dev
  # the PostgreSQL history tests' server: a throwaway PostgreSQL 15 cluster on loopback
  # (tests/support/pg_cluster.sh). Its main cluster on 5432 is left as the package makes it
  postgresql
  # the benchmarks' reference (numpy's prefix-sum OADEV) and their peak-memory readings
  python3-numpy
  # report rendering: VTK with an EGL surfaceless context (no X server), fonts, PDF tools
  libvtk9-dev libegl-dev libegl-mesa0 libgl1-mesa-dri fonts-dejavu-core poppler-utils libcairo2-dev
  # report.html: dygraphs (inlined into the page at build time: zoom and hover readout of the
  # Allan curves), and headless Chromium with its driver for the test that opens the page
  libjs-dygraphs chromium chromium-driver
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
# The man-db trigger costs seconds on every install and nobody reads man pages in CI.
echo 'man-db man-db/auto-update boolean false' | $SUDO debconf-set-selections 2>/dev/null || true
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
