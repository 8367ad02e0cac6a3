// Writes a CSV of any length as MCAP exactly as make_fixtures.mjs writes the main zstd fixtures (one /imu
// sensor_msgs/msg/Imu per row, zstd chunks of 32 KiB, full summary), for the benchmark of a 1 h x 400 Hz log
// (1.44 M messages, tests/bench/). The CSV is read line by line and each chunk goes to the file when it is full,
// so memory holds one chunk and the indexes, never the log.
//
//   cd tests/support/ros2_fixtures && npm ci && node make_bench_mcap.mjs CSV OUT.mcap
//
// Given tests/fixtures/ros2/static.csv it writes a copy of static_zstd.mcap, byte for byte.

import { FileWritable, streamCsv, writeImuLog } from "./make_fixtures.mjs";

async function main() {
  const [csv, out] = process.argv.slice(2);
  if (!csv || !out) {
    console.error("usage: node make_bench_mcap.mjs CSV OUT.mcap");
    process.exit(2);
  }
  const writable = new FileWritable(out);
  let rows = 0;
  const counted = async function* () {
    for await (const row of streamCsv(csv)) {
      rows++;
      yield row;
    }
  };
  try {
    await writeImuLog(writable, counted(), "zstd");
  } finally {
    writable.close();
  }
  console.log(`${out}: ${rows} /imu messages, ${writable.position()} bytes`);
}

main().catch((err) => {
  console.error(err);
  process.exit(1);
});
