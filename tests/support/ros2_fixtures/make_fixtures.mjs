// Writes inswb's ROS 2 MCAP test fixtures (tests/fixtures/ros2/README.md) with Foxglove's own MCAP writer
// (@mcap/core McapWriter) and CDR writer (@foxglove/cdr CdrWriter), from the CSVs inswb simulated, then reads
// every file back with @mcap/core's readers and checks each message against its CSV row.
//
//   cd tests/support/ros2_fixtures && npm ci && node make_fixtures.mjs [OUT_DIR]
//
// OUT_DIR defaults to tests/fixtures/ros2 (where the CSVs are read from). make_bench_mcap.mjs imports the
// pieces exported here, so that the benchmark log is written exactly as the main zstd fixtures are.

import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import { createRequire } from "node:module";
import os from "node:os";
import path from "node:path";
import readline from "node:readline";
import { fileURLToPath } from "node:url";

import { CdrReader, CdrWriter, EncapsulationKind } from "@foxglove/cdr";
import zstd from "@foxglove/wasm-zstd";
import { LIBRARY_IDENTIFIER, McapIndexedReader, McapStreamReader, McapWriter } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import lz4 from "lz4js";

const HERE = path.dirname(fileURLToPath(import.meta.url));
const CSV_DIR = path.resolve(HERE, "../../fixtures/ros2");
const CDR_VERSION = createRequire(import.meta.url)("@foxglove/cdr/package.json").version;

// ---- conventions (the README's "Conventions") -------------------------------------------------------------
export const T0_S = 1700000000n; // header.stamp = T0 + the CSV's t, exactly (the decimal string, not a float)
export const LOG_DELAY_NS = 1000000n; // log_time = publish_time = header.stamp + 1 ms (a recorder's delivery)
export const CHUNK_SIZE_BYTES = 32 * 1024; // the main fixtures: several chunks each
const VARIANT_CHUNK_SIZE_BYTES = 4 * 1024; // the small variants: a few chunks each
const NS_PER_S = 1000000000n;
export const LIBRARY = `${LIBRARY_IDENTIFIER} (@mcap/core McapWriter) + @foxglove/cdr ${CDR_VERSION} CdrWriter; ` +
                       "inswb tests/support/ros2_fixtures";
// REP-145: element 0 = -1 says "no orientation estimate". The diagonals are the IMU500 white noise at 10 Hz:
// 0.007 deg/rt-h -> (6.4e-6 rad/s)^2, 0.0288 m/s/rt-h -> (1.5e-3 m/s^2)^2.
const ORIENTATION_COVARIANCE = [-1, 0, 0, 0, 0, 0, 0, 0, 0];
const diagonal = (v) => [v, 0, 0, 0, v, 0, 0, 0, v];
const GYRO_COVARIANCE = diagonal(4.1e-11);
const ACCEL_COVARIANCE = diagonal(2.3e-6);
// What rosbag2 (Jazzy) stores as a channel's offered_qos_profiles for a default sensor publisher.
const QOS_PROFILES = [
  "- history: 3", "  depth: 0", "  reliability: 1", "  durability: 2", "  deadline:", "    sec: 9223372036",
  "    nsec: 854775807", "  lifespan:", "    sec: 9223372036", "    nsec: 854775807", "  liveliness: 1",
  "  liveliness_lease_duration:", "    sec: 9223372036", "    nsec: 854775807",
  "  avoid_ros_namespace_conventions: false", ""].join("\n");

// ---- message definitions ----------------------------------------------------------------------------------
// The .msg files of ros2/common_interfaces and ros2/rcl_interfaces (Jazzy-era texts, comments included), keyed
// as the "MSG:" lines of a ros2msg schema name them.
const MSG_TEXTS = {
  "sensor_msgs/Imu": `# This is a message to hold data from an IMU (Inertial Measurement Unit)
#
# Accelerations should be in m/s^2 (not in g's), and rotational velocity should be in rad/sec
#
# If the covariance of the measurement is known, it should be filled in (if all you know is the
# variance of each measurement, e.g. from the datasheet, just put those along the diagonal)
# A covariance matrix of all zeros will be interpreted as "covariance unknown", and to use the
# data a covariance will have to be assumed or gotten from some other source
#
# If you have no estimate for one of the data elements (e.g. your IMU doesn't produce an
# orientation estimate), please set element 0 of the associated covariance matrix to -1
# If you are interpreting this message, please check for a value of -1 in the first element of each
# covariance matrix, and disregard the associated estimate.

std_msgs/Header header

geometry_msgs/Quaternion orientation
float64[9] orientation_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance # Row major x, y z
`,
  "sensor_msgs/MagneticField": `# Measurement of the Magnetic Field vector at a specific location.

# If the covariance of the measurement is known, it should be filled in.
# If all you know is the variance of each measurement, e.g. from the datasheet,
# just put those along the diagonal.
# A covariance matrix of all zeros will be interpreted as "covariance unknown",
# and to use the data a covariance will have to be assumed or gotten from some
# other source.

std_msgs/Header header               # timestamp is the time the
                                           # field was measured
                                           # frame_id is the location and orientation
                                           # of the field measurement

geometry_msgs/Vector3 magnetic_field # x, y, and z components of the
                                           # field vector in Tesla
                                           # If your sensor does not output 3 axes,
                                           # put NaNs in the components not reported.

float64[9] magnetic_field_covariance       # Row major about x, y, z axes
                                           # 0 is interpreted as variance unknown
`,
  "sensor_msgs/Temperature": `# Single temperature reading.

std_msgs/Header header # timestamp is the time the temperature was measured
                             # frame_id is the location of the temperature reading

float64 temperature          # Measurement of the Temperature in Degrees Celsius.

float64 variance             # 0 is interpreted as variance unknown.
`,
  "std_msgs/String": `# This was originally provided as an example message.
# It is deprecated as of Foxy
# It is recommended to create your own semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

string data
`,
  "std_msgs/Header": `# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
`,
  "builtin_interfaces/Time": `# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.
# e.g.
# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}
# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}
uint32 nanosec
`,
  "geometry_msgs/Quaternion": `# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
`,
  "geometry_msgs/Vector3": `# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z
`,
};
const PRIMITIVES = new Set(["bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
                            "int32", "uint32", "int64", "uint64", "string", "wstring"]);

// The non-primitive field types of a .msg text, sorted as rosbag2 keeps them (a std::set of names).
function fieldTypes(text, pkg) {
  const types = new Set();
  for (const raw of text.split("\n")) {
    const line = raw.replace(/#.*/, "").trim();
    if (!line) continue;
    const type = line.split(/\s+/)[0].replace(/\[[^\]]*\]$/, "");
    if (!PRIMITIVES.has(type)) types.add(type.includes("/") ? type : `${pkg}/${type}`);
  }
  return [...types].sort();
}

// The complete ros2msg definition as rosbag2 records it: the type's own text, then depth-first every dependency
// not yet written, each after "\n", 80 '=' and "MSG: pkg/Name" (rosbag2 docs/message_definition_encoding.md).
export function fullDefinition(schemaName) {
  const seen = new Set();
  const expand = (name) => {
    const text = MSG_TEXTS[name];
    if (text === undefined) throw new Error(`no .msg text for ${name}`);
    let out = text;
    for (const dep of fieldTypes(text, name.split("/")[0])) {
      if (seen.has(dep)) continue;
      seen.add(dep);
      out += `\n${"=".repeat(80)}\nMSG: ${dep}\n${expand(dep)}`;
    }
    return out;
  };
  return expand(schemaName.replace("/msg/", "/"));
}

// ---- inswb's CSV ------------------------------------------------------------------------------------------
const CSV_UNITS = { t: "s", gx: "rad/s", gy: "rad/s", gz: "rad/s", ax: "m/s^2", ay: "m/s^2", az: "m/s^2" };

// t in seconds as a decimal string -> integer nanoseconds, exactly.
function secondsToNs(text, where) {
  const m = /^(\d+)(?:\.(\d*))?$/.exec(text);
  if (!m) throw new Error(`${where}: t = '${text}' is not a plain non-negative decimal`);
  const frac = m[2] ?? "";
  if (/[^0]/.test(frac.slice(9))) throw new Error(`${where}: t = '${text}' is finer than a nanosecond`);
  return BigInt(m[1]) * NS_PER_S + BigInt(frac.slice(0, 9).padEnd(9, "0"));
}

// Reads inswb's CSV one line at a time: '#' comments, a header t,gx,gy,gz,ax,ay,az (any order, optional
// [unit] suffixes, which must be the SI units: nothing is converted), then rows.
export class CsvParser {
  constructor(file) {
    this.file = file;
    this.lineNo = 0;
    this.rowCount = 0;
    this.columns = undefined;
  }

  // A row {index, tNs, gyroFrd, accelFrd} for a data line; undefined for a comment, a blank or the header.
  line(text) {
    const where = `${this.file}:${++this.lineNo}`;
    const trimmed = text.trim();
    if (!trimmed || trimmed.startsWith("#")) return undefined;
    const cells = trimmed.split(",").map((c) => c.trim());
    if (!this.columns) {
      this.columns = {};
      cells.forEach((cell, i) => {
        const m = /^([a-z]+)\s*(?:\[([^\]]*)\])?$/i.exec(cell);
        if (!m) throw new Error(`${where}: header cell '${cell}' is not name[unit]`);
        const name = m[1].toLowerCase();
        if (m[2] !== undefined && CSV_UNITS[name] !== undefined && m[2] !== CSV_UNITS[name]) {
          throw new Error(`${where}: ${name} is in [${m[2]}], this script takes [${CSV_UNITS[name]}] only`);
        }
        this.columns[name] = i;
      });
      for (const name of Object.keys(CSV_UNITS)) {
        if (this.columns[name] === undefined) throw new Error(`${where}: the header has no column ${name}`);
      }
      return undefined;
    }
    const number = (name) => {
      const cell = cells[this.columns[name]];
      const value = cell === undefined || cell === "" ? NaN : Number(cell);
      if (!Number.isFinite(value)) throw new Error(`${where}: ${name} = '${cell}' is not a finite number`);
      return value;
    };
    return {
      index: this.rowCount++,
      tNs: secondsToNs(cells[this.columns.t], where),
      gyroFrd: ["gx", "gy", "gz"].map(number),
      accelFrd: ["ax", "ay", "az"].map(number),
    };
  }
}

export function readCsv(file) {
  const parser = new CsvParser(file);
  return fs.readFileSync(file, "utf8").split("\n").map((l) => parser.line(l)).filter((r) => r !== undefined);
}

// The rows of a CSV of any length, read line by line (make_bench_mcap.mjs).
export async function* streamCsv(file) {
  const parser = new CsvParser(file);
  const lines = readline.createInterface({ input: fs.createReadStream(file), crlfDelay: Infinity });
  for await (const line of lines) {
    const row = parser.line(line);
    if (row !== undefined) yield row;
  }
}

// ---- CDR --------------------------------------------------------------------------------------------------
// REP-103: a sensor_msgs/Imu is in FLU; the CSV is FRD. The same axis flip either way.
const flipYZ = ([x, y, z]) => [x, -y, -z];
const stampOf = (ns) => ({ sec: Number(ns / NS_PER_S), nanosec: Number(ns % NS_PER_S) });

function writeHeader(w, stampNs, frameId) {
  const { sec, nanosec } = stampOf(stampNs);
  w.int32(sec).uint32(nanosec).string(frameId);
}

function writeVector(w, v) {
  for (const x of v) w.float64(x);
}

function encodeImu(row, stampNs, frameId, kind) {
  const w = new CdrWriter({ kind, size: 512 });
  writeHeader(w, stampNs, frameId);
  writeVector(w, [0, 0, 0, 1]);
  w.float64Array(ORIENTATION_COVARIANCE, false);
  writeVector(w, flipYZ(row.gyroFrd));
  w.float64Array(GYRO_COVARIANCE, false);
  writeVector(w, flipYZ(row.accelFrd));
  w.float64Array(ACCEL_COVARIANCE, false);
  return w.data;
}

function encodeTemperature(stampNs, celsius, variance) {
  const w = new CdrWriter({ kind: EncapsulationKind.CDR_LE });
  writeHeader(w, stampNs, "imu");
  w.float64(celsius).float64(variance);
  return w.data;
}

function encodeString(text) {
  const w = new CdrWriter({ kind: EncapsulationKind.CDR_LE });
  w.string(text);
  return w.data;
}

const MAGNETIC_FIELD_T = [2.8e-5, -1.0e-6, -3.1e-5]; // a plausible field at Tainan, FLU
const MAGNETIC_COVARIANCE = diagonal(1e-14);

function encodeMagneticField(stampNs) {
  const w = new CdrWriter({ kind: EncapsulationKind.CDR_LE });
  writeHeader(w, stampNs, "imu");
  writeVector(w, MAGNETIC_FIELD_T);
  w.float64Array(MAGNETIC_COVARIANCE, false);
  return w.data;
}

// Decoders for the check: plain objects that the expectations below spell out.
const readHeader = (r) => ({ sec: r.int32(), nanosec: r.uint32(), frameId: r.string() });
const readVector = (r, n) => Array.from({ length: n }, () => r.float64());
const DECODERS = {
  "sensor_msgs/msg/Imu": (r) => ({
    header: readHeader(r), orientation: readVector(r, 4), orientationCovariance: readVector(r, 9),
    gyroFrd: flipYZ(readVector(r, 3)), gyroCovariance: readVector(r, 9),
    accelFrd: flipYZ(readVector(r, 3)), accelCovariance: readVector(r, 9)}),
  "sensor_msgs/msg/Temperature": (r) => ({ header: readHeader(r), temperature: r.float64(), variance: r.float64() }),
  "std_msgs/msg/String": (r) => ({ data: r.string() }),
  "sensor_msgs/msg/MagneticField": (r) => ({ header: readHeader(r), field: readVector(r, 3),
                                             covariance: readVector(r, 9) }),
};
const headerOf = (stampNs, frameId) => ({ ...stampOf(stampNs), frameId });

// ---- messages ---------------------------------------------------------------------------------------------
// One /imu message of a CSV row: {topic, schema, logTime, data, expected}; the stamp rule and CDR kind vary.
export function imuMessage(row, { topic = "/imu", frameId = "imu", kind = EncapsulationKind.CDR_LE,
                                  zeroStamp = false, lagNs = LOG_DELAY_NS } = {}) {
  const stampNs = T0_S * NS_PER_S + row.tNs;
  const headerStampNs = zeroStamp ? 0n : stampNs;
  return {
    topic, schema: "sensor_msgs/msg/Imu", logTime: stampNs + lagNs, sequence: row.index,
    data: encodeImu(row, headerStampNs, frameId, kind),
    expected: { header: headerOf(headerStampNs, frameId), orientation: [0, 0, 0, 1],
                orientationCovariance: ORIENTATION_COVARIANCE, gyroFrd: row.gyroFrd, gyroCovariance: GYRO_COVARIANCE,
                accelFrd: row.accelFrd, accelCovariance: ACCEL_COVARIANCE },
  };
}

// ---- writing ----------------------------------------------------------------------------------------------
export class MemoryWritable {
  #parts = [];
  #size = 0n;
  position() { return this.#size; }
  async write(buffer) {
    this.#parts.push(Uint8Array.from(buffer)); // the writer reuses its buffer: keep a copy
    this.#size += BigInt(buffer.byteLength);
  }
  bytes() { return Buffer.concat(this.#parts); }
}

export class FileWritable {
  #fd;
  #size = 0n;
  constructor(file) { this.#fd = fs.openSync(file, "w"); }
  position() { return this.#size; }
  async write(buffer) {
    for (let done = 0; done < buffer.byteLength;) done += fs.writeSync(this.#fd, buffer, done);
    this.#size += BigInt(buffer.byteLength);
  }
  close() { fs.closeSync(this.#fd); }
}

// MCAP's lz4 is the LZ4 frame format (mcap.dev/spec §Chunk): lz4js writes frames. zstd at its default level 3.
export const COMPRESSORS = {
  none: undefined,
  lz4: (data) => ({ compression: "lz4", compressedData: lz4.compress(data) }),
  zstd: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }),
};

// An MCAP writer of the ros2 profile with a topic registry: each topic once, each schema once.
export async function openRos2Writer(writable, { compression = "none", chunkSize = CHUNK_SIZE_BYTES, options = {} } = {}) {
  await zstd.isLoaded;
  const writer = new McapWriter({ writable, chunkSize, compressChunk: COMPRESSORS[compression], ...options });
  await writer.start({ profile: "ros2", library: LIBRARY });
  const schemas = new Map();
  const channels = new Map();
  return {
    async add(message) {
      if (!channels.has(message.topic)) {
        if (!schemas.has(message.schema)) {
          schemas.set(message.schema, await writer.registerSchema({
            name: message.schema, encoding: "ros2msg",
            data: new TextEncoder().encode(fullDefinition(message.schema))}));
        }
        channels.set(message.topic, await writer.registerChannel({
          topic: message.topic, messageEncoding: "cdr", schemaId: schemas.get(message.schema),
          metadata: new Map([["offered_qos_profiles", QOS_PROFILES]])}));
      }
      await writer.addMessage({ channelId: channels.get(message.topic), sequence: message.sequence,
                                logTime: message.logTime, publishTime: message.logTime, data: message.data });
    },
    end: () => writer.end(),
  };
}

// The main fixtures and the benchmark log: one /imu message per row, chunked, full summary.
export async function writeImuLog(writable, rows, compression, chunkSize = CHUNK_SIZE_BYTES) {
  const out = await openRos2Writer(writable, { compression, chunkSize });
  for await (const row of rows) await out.add(imuMessage(row));
  await out.end();
}

// ---- the fixtures -----------------------------------------------------------------------------------------
// Messages of several topics in log-time order (stable: equal times keep the order of the lists).
const merge = (...lists) => lists.flat().map((m, i) => [m, i]).sort(
    ([a, i], [b, j]) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : i - j)).map(([m]) => m);
const atSeconds = (s) => T0_S * NS_PER_S + BigInt(s) * NS_PER_S;
const BATCH_LAGS_MS = [5, 9, 13, 17, 21, 25]; // batched.mcap: the lag cycles through these, row after row

function fixtures(staticRows, accelRows) {
  const main = [];
  for (const [name, rows] of [["static", staticRows], ["accel", accelRows]]) {
    for (const compression of ["none", "lz4", "zstd"]) {
      main.push({ file: `${name}_${compression}.mcap`, main: true, rows, compression, summary: true,
                  messages: rows.map((row) => imuMessage(row)) });
    }
  }
  const first50 = staticRows.slice(0, 50);
  const imu50 = (opts) => first50.map((row) => imuMessage(row, opts));
  // zstd chunks keep the variants small (the budget: < 1 MB in all); noindex.mcap takes lz4.
  const small = { chunkSize: VARIANT_CHUNK_SIZE_BYTES, compression: "zstd", summary: true };
  const variants = [
    { file: "unchunked.mcap", messages: imu50(), options: { useChunks: false } },
    { file: "nosummary.mcap", messages: imu50(), summary: false,
      options: { useStatistics: false, repeatSchemas: false, repeatChannels: false, useChunkIndex: false,
                 useAttachmentIndex: false, useMetadataIndex: false, useSummaryOffsets: false } },
    { file: "noindex.mcap", messages: imu50(), compression: "lz4", options: { useMessageIndex: false } },
    { file: "bigendian.mcap", messages: imu50({ kind: EncapsulationKind.CDR_BE }) },
    { file: "zerostamps.mcap", messages: imu50({ zeroStamp: true }) },
    { file: "two_imu.mcap", messages: merge(imu50(), accelRows.filter((r) => r.tNs <= 5n * NS_PER_S).map(
        (row) => imuMessage(row, { topic: "/imu2", frameId: "imu2" }))) },
    { file: "with_string.mcap", messages: merge(imu50(), [1, 2, 3, 4, 5].map((s, i) => ({
        topic: "/status", schema: "std_msgs/msg/String", logTime: atSeconds(s) + LOG_DELAY_NS, sequence: i,
        data: encodeString(`driver ok ${s} s`), expected: { data: `driver ok ${s} s` } }))) },
    { file: "with_temp.mcap", messages: merge(staticRows.slice(0, 100).map((row) => imuMessage(row)),
        Array.from({ length: 11 }, (_, s) => ({
          topic: "/imu/temperature", schema: "sensor_msgs/msg/Temperature", logTime: atSeconds(s) + LOG_DELAY_NS,
          sequence: s, data: encodeTemperature(atSeconds(s), 20 + 0.5 * s, 0.01),
          expected: { header: headerOf(atSeconds(s), "imu"), temperature: 20 + 0.5 * s, variance: 0.01 } }))) },
    { file: "wrong_type.mcap", messages: first50.map((row) => {
        const stampNs = T0_S * NS_PER_S + row.tNs;
        return { topic: "/imu", schema: "sensor_msgs/msg/MagneticField", logTime: stampNs + LOG_DELAY_NS,
                 sequence: row.index, data: encodeMagneticField(stampNs),
                 expected: { header: headerOf(stampNs, "imu"), field: MAGNETIC_FIELD_T,
                             covariance: MAGNETIC_COVARIANCE } };
      }) },
    { file: "batched.mcap", messages: first50.map(
        (row, i) => imuMessage(row, { lagNs: BigInt(BATCH_LAGS_MS[i % BATCH_LAGS_MS.length]) * LOG_DELAY_NS })) },
  ].map((v) => ({ ...small, ...v }));
  return [...main, ...variants];
}

async function writeFixture(fixture, file) {
  const writable = new MemoryWritable();
  if (fixture.main) {
    await writeImuLog(writable, fixture.rows, fixture.compression);
  } else {
    const out = await openRos2Writer(writable, fixture);
    for (const message of fixture.messages) await out.add(message);
    await out.end();
  }
  fs.writeFileSync(file, writable.bytes());
}

// ---- the check --------------------------------------------------------------------------------------------
const bufferReadable = (bytes) => ({
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
});
const byTimeThenTopic = (a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 :
                                   a.topic < b.topic ? -1 : a.topic > b.topic ? 1 : 0);

function compareMessages(file, reader, got, expected) {
  assert.equal(got.length, expected.length, `${file}: ${reader} read ${got.length} messages`);
  const want = [...expected].sort(byTimeThenTopic);
  [...got].sort(byTimeThenTopic).forEach((m, i) => {
    const e = want[i];
    const where = `${file}: ${reader}: message ${i} (${e.topic})`;
    assert.equal(m.topic, e.topic, where);
    assert.equal(m.schema, e.schema, where);
    assert.equal(m.logTime, e.logTime, where);
    assert.equal(m.publishTime, e.logTime, where);
    assert.equal(m.sequence, e.sequence, where);
    const r = new CdrReader(m.data);
    const kind = e.schema === "sensor_msgs/msg/Imu" && file === "bigendian.mcap" ? EncapsulationKind.CDR_BE
                                                                                 : EncapsulationKind.CDR_LE;
    assert.equal(r.kind, kind, `${where}: CDR kind`);
    assert.deepStrictEqual(DECODERS[m.schema](r), e.expected, where);
  });
}

// An independent decompressor (the lz4 or zstd command) must give the bytes @mcap/support's gives.
function checkWithCli(file, chunk, decompressed) {
  const tool = chunk.compression;
  const tmp = path.join(os.tmpdir(), `ros2_fixture_chunk.${tool}`);
  fs.writeFileSync(tmp, chunk.records);
  let out;
  try {
    out = execFileSync(tool, ["-d", "-c", "-q", tmp], { maxBuffer: 1 << 28 });
  } catch (err) {
    if (err.code === "ENOENT") return `${tool} command not installed: chunk not cross-checked`;
    throw err;
  } finally {
    fs.rmSync(tmp, { force: true });
  }
  assert.ok(Buffer.from(decompressed).equals(out), `${file}: the ${tool} command decompresses a chunk otherwise`);
  return `${tool} -d agrees`;
}

async function verifyFixture(fixture, file) {
  const name = path.basename(file);
  const bytes = fs.readFileSync(file);
  const handlers = await loadDecompressHandlers();
  const report = { file: name, bytes: bytes.byteLength, records: {}, cli: new Set() };

  // The stream reader sees every record and checks every chunk's CRC.
  const stream = new McapStreamReader({ decompressHandlers: handlers, includeChunks: true });
  stream.append(bytes);
  const schemas = new Map();
  const channels = new Map();
  const streamed = [];
  for (let rec; (rec = stream.nextRecord());) {
    report.records[rec.type] = (report.records[rec.type] ?? 0) + 1;
    if (rec.type === "Header") {
      assert.deepEqual([rec.profile, rec.library], ["ros2", LIBRARY], `${name}: header`);
    } else if (rec.type === "Schema") {
      assert.equal(rec.encoding, "ros2msg", `${name}: schema encoding`);
      assert.equal(new TextDecoder().decode(rec.data), fullDefinition(rec.name), `${name}: schema text`);
      schemas.set(rec.id, rec.name);
    } else if (rec.type === "Channel") {
      assert.equal(rec.messageEncoding, "cdr", `${name}: message encoding`);
      channels.set(rec.id, { topic: rec.topic, schema: schemas.get(rec.schemaId) });
    } else if (rec.type === "Message") {
      streamed.push({ ...rec, ...channels.get(rec.channelId) });
    } else if (rec.type === "Chunk" && rec.compression !== "") {
      report.cli.add(checkWithCli(name, rec, handlers[rec.compression](rec.records, rec.uncompressedSize)));
    } else if (rec.type === "Footer") {
      assert.equal(rec.summaryStart === 0n, !fixture.summary, `${name}: summary_start ${rec.summaryStart}`);
    }
  }
  assert.ok(stream.done(), `${name}: the stream reader did not reach the closing magic`);
  compareMessages(name, "McapStreamReader", streamed, fixture.messages);

  if (fixture.summary) {
    const reader = await McapIndexedReader.Initialize({ readable: bufferReadable(bytes), decompressHandlers: handlers });
    if (reader.statistics) assert.equal(reader.statistics.messageCount, BigInt(fixture.messages.length), name);
    const readAll = async () => {
      const indexed = [];
      for await (const m of reader.readMessages()) {
        const channel = reader.channelsById.get(m.channelId);
        indexed.push({ ...m, topic: channel.topic, schema: reader.schemasById.get(channel.schemaId).name });
      }
      return indexed;
    };
    // McapIndexedReader reads messages through the chunk and message indexes only. Without chunks
    // (unchunked.mcap) it finds no message and says nothing; without message indexes (noindex.mcap) it refuses
    // the file that McapWriter wrote. The stream reader above has read both.
    if (fixture.options?.useMessageIndex === false) {
      await assert.rejects(readAll(), /chunk index without message indexes/, name);
      report.indexed = "refuses the file";
    } else {
      const indexed = await readAll();
      report.indexed = indexed.length;
      compareMessages(name, "McapIndexedReader", indexed, fixture.options?.useChunks === false ? [] : fixture.messages);
    }
  }
  return report;
}

// ---- main -------------------------------------------------------------------------------------------------
async function main() {
  const outDir = path.resolve(process.argv[2] ?? CSV_DIR);
  fs.mkdirSync(outDir, { recursive: true });
  const staticRows = readCsv(path.join(CSV_DIR, "static.csv"));
  const accelRows = readCsv(path.join(CSV_DIR, "accel.csv"));
  for (const fixture of fixtures(staticRows, accelRows)) {
    const file = path.join(outDir, fixture.file);
    await writeFixture(fixture, file);
    const r = await verifyFixture(fixture, file);
    const topics = {};
    for (const m of fixture.messages) topics[m.topic] = (topics[m.topic] ?? 0) + 1;
    const records = Object.entries(r.records).map(([k, v]) => `${k} ${v}`).join(", ");
    console.log(`${r.file}: ${r.bytes} bytes; ${JSON.stringify(topics)}; indexed reader ${r.indexed ?? "-"}; ` +
                `${[...r.cli].join("; ") || "no compressed chunk"}\n    records: ${records}`);
  }
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main().catch((err) => {
    console.error(err);
    process.exit(1);
  });
}
