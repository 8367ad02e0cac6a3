// Writes a CSV of any length as MCAP as make_fixtures.mjs writes the main zstd fixtures (one /imu
// sensor_msgs/msg/Imu per row, zstd chunks, full summary), for the benchmark of a 1 h x 400 Hz log
// (1.44 M messages, tests/bench/). The CSV is read line by line and each chunk goes to the file when it is full,
// so memory holds one chunk and the indexes, never the log. CHUNK_KIB: 768 is what `ros2 bag record -s mcap`
// writes (the MCAP C++ writer's default chunk size); the fixtures' 32 is the default here.
//
//   cd tests/support/ros2_fixtures && npm ci && node make_bench_mcap.mjs CSV OUT.mcap [CHUNK_KIB]
//
// Given tests/fixtures/ros2/static.csv (and no CHUNK_KIB) it writes a copy of static_zstd.mcap, byte for byte.

import { FileWritable, streamCsv, writeImuLog } from "./make_fixtures.mjs";

async function main() {
  const [csv, out, chunkKib] = process.argv.slice(2);
  if (!csv || !out || (chunkKib !== undefined && !(Number(chunkKib) >= 1))) {
    console.error("usage: node make_bench_mcap.mjs CSV OUT.mcap [CHUNK_KIB]");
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
    await writeImuLog(writable, counted(), "zstd", chunkKib === undefined ? undefined : Number(chunkKib) * 1024);
  } finally {
    writable.close();
  }
  console.log(`${out}: ${rows} /imu messages, ${writable.position()} bytes`);
}

main().catch((err) => {
  console.error(err);
  process.exit(1);
});
