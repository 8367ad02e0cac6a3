#!/usr/bin/python3
"""Writes an inswb CSV (t [s], gx..gz [rad/s], ax..az [m/s^2], FRD body axes) as a rosbag2 bag of
sensor_msgs/msg/Imu, without ROS: Python's sqlite3 for the storage, CDR (XCDR1) packed by hand
with struct, the `zstd` command-line tool for compression. It shares no code with inswb's reader,
so that the tests compare two independent readings of the rosbag2 layout.

Conventions as tests/support/csv_to_rosbag.py (the ROS 1 equivalent): REP-103 axes (FRD -> FLU:
y and z negated), header.stamp = t0 + t with the nanoseconds taken exactly from the decimal text,
record time (messages.timestamp) = stamp + 1 ms, orientation_covariance[0] = -1 (REP-145).

The layouts are those of rosbag2_storage_sqlite3's SqliteStorage::initialize():
  foxy    topics(id, name, type, serialization_format, offered_qos_profiles), messages; no schema
  humble  + schema(schema_version 3, ros_distro), metadata (left empty, as Humble leaves it)
  iron    schema_version 4: topics.type_description_hash, message_definitions, a metadata row
metadata.yaml follows rosbag2_storage's yaml.hpp (version 4: no files list; 5: files; 6:
custom_data; 7: type_description_hash; 8: ros_distro; 9: offered_qos_profiles as a sequence).
With --compression-mode file each bag file is compressed as <name>.zstd and listed so (as
SequentialCompressionWriter does); with message every data blob is one zstd frame.

usage: csv_to_rosbag2.py CSV OUT [--layout foxy|humble|iron] [--folder] [--split N]
       [--compression-mode none|file|message] [--zero-stamps] [--topic /imu]
       [--extra-imu-topic NAME] [--extra-topic NAME:TYPE] [--temp-topic NAME] [--big-endian]
       [--storage-id NAME] [--compression-format NAME] [--metadata-version N] [--t0 1700000000]
OUT is a folder (created) with --folder, else a single .db3 file.
"""
import argparse
import decimal
import hashlib
import json
import os
import sqlite3
import struct
import subprocess
import sys
import tempfile

NS = 10**9
QOS_TEXT = ("- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 9223372036\n"
            "    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n"
            "  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n"
            "  avoid_ros_namespace_conventions: false")

# The .msg texts (ros2/common_interfaces, rcl_interfaces) and the way rosbag2's
# LocalMessageDefinitionSource joins them: the main text, then for every dependency (sorted,
# depth first) "\n" + 80 '=' + "\nMSG: pkg/Type\n" + its text.
IMU_MSG = """# This is a message to hold data from an IMU (Inertial Measurement Unit)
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
"""
QUATERNION_MSG = """# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
"""
VECTOR3_MSG = """# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z
"""
HEADER_MSG = """# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
"""
TIME_MSG = """# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.
# e.g.
# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}
# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}
uint32 nanosec
"""
TEMPERATURE_MSG = """# Single temperature reading.

std_msgs/Header header # timestamp is the time the temperature was measured
                             # frame_id is the location of the temperature reading

float64 temperature      # Measurement of the Temperature in Degrees Celsius.

float64 variance         # 0 is interpreted as variance unknown.
"""
STRING_MSG = """# This was originally provided as an example message.
# It is deprecated as of Foxy
# It is recommended to create your own semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

string data
"""


def delimited(name, text):
    return "\n" + "=" * 80 + "\nMSG: " + name + "\n" + text


HEADER_DEPS = delimited("std_msgs/Header", HEADER_MSG) + delimited("builtin_interfaces/Time", TIME_MSG)
DEFINITIONS = {
    "sensor_msgs/msg/Imu": IMU_MSG + delimited("geometry_msgs/Quaternion", QUATERNION_MSG) +
    delimited("geometry_msgs/Vector3", VECTOR3_MSG) + HEADER_DEPS,
    "sensor_msgs/msg/Temperature": TEMPERATURE_MSG + HEADER_DEPS,
    "std_msgs/msg/String": STRING_MSG,
}


class Cdr:
    """XCDR1 (plain CDR): primitives aligned to their size, counted from the end of the 4-byte
    encapsulation header (0x0001 little endian, 0x0000 big endian; options 0)."""

    def __init__(self, big_endian):
        self.e = ">" if big_endian else "<"
        self.head = b"\x00\x00\x00\x00" if big_endian else b"\x00\x01\x00\x00"
        self.body = bytearray()

    def put(self, fmt, *values):
        size = struct.calcsize("<" + fmt[-1])  # the element's size: "9d" aligns to 8
        self.body += b"\x00" * (-len(self.body) % size)
        self.body += struct.pack(self.e + fmt, *values)

    def string(self, text):
        raw = text.encode() + b"\x00"
        self.put("I", len(raw))
        self.body += raw

    def header(self, stamp_ns, frame):
        self.put("i", stamp_ns // NS)
        self.put("I", stamp_ns % NS)
        self.string(frame)

    def bytes(self):
        return bytes(self.head + self.body)


def imu_cdr(big_endian, stamp_ns, gyro_flu, acc_flu):
    c = Cdr(big_endian)
    c.header(stamp_ns, "imu_link")
    c.put("4d", 0.0, 0.0, 0.0, 1.0)
    c.put("9d", -1.0, *([0.0] * 8))
    c.put("3d", *gyro_flu)
    c.put("9d", *([0.0] * 9))
    c.put("3d", *acc_flu)
    c.put("9d", *([0.0] * 9))
    return c.bytes()


def temperature_cdr(big_endian, stamp_ns, celsius):
    c = Cdr(big_endian)
    c.header(stamp_ns, "imu_link")
    c.put("d", celsius)
    c.put("d", 0.0)
    return c.bytes()


def string_cdr(big_endian, text):
    c = Cdr(big_endian)
    c.string(text)
    return c.bytes()


def exact_ns(text):
    """Seconds as decimal text -> integer nanoseconds, without a binary float in between."""
    return int((decimal.Decimal(text.strip()) * NS).to_integral_value(decimal.ROUND_HALF_EVEN))


def read_csv(path):
    with open(path) as f:
        lines = [r for r in f if r.strip() and not r.lstrip().startswith("#")]
    names = [h.split("[")[0].strip() for h in lines[0].split(",")]
    rows = []
    for line in lines[1:]:
        r = dict(zip(names, line.strip().split(",")))
        rows.append((exact_ns(r["t"]), [float(r[k]) for k in ("gx", "gy", "gz")],
                     [float(r[k]) for k in ("ax", "ay", "az")]))
    return rows


def messages(a, rows):
    """(record time [ns], topic, cdr bytes) in recording order."""
    t0 = a.t0 * NS
    out = []
    imu_topics = [a.topic] + ([a.extra_imu_topic] if a.extra_imu_topic else [])
    for t_ns, g, f in rows:
        stamp = t0 + t_ns
        data = imu_cdr(a.big_endian, 0 if a.zero_stamps else stamp, [g[0], -g[1], -g[2]], [f[0], -f[1], -f[2]])
        for topic in imu_topics:
            out.append((stamp + 1000000, topic, data))
    first, last = rows[0][0], rows[-1][0]
    if a.temp_topic:
        k = 0
        while first + k * NS <= last:
            t = first + k * NS
            celsius = 20.0 + 5.0 * (t - first) / max(last - first, 1)
            out.append((t0 + t + 1000000, a.temp_topic, temperature_cdr(a.big_endian, t0 + t, celsius)))
            k += 1
    if a.extra_topic:
        name, _, kind = a.extra_topic.partition(":")
        for k, t in enumerate((first, (first + last) // 2, last)):
            if kind == "std_msgs/msg/String":
                data = string_cdr(a.big_endian, "status %d written by inswb's tests" % k)
            else:
                data = Cdr(a.big_endian).head + b"\x00" * 8
            out.append((t0 + t + 1000000, name, data))
    out.sort(key=lambda m: m[0])  # stable: equal times keep their order
    return out


def topic_types(a):
    types = {a.topic: "sensor_msgs/msg/Imu"}
    if a.extra_imu_topic:
        types[a.extra_imu_topic] = "sensor_msgs/msg/Imu"
    if a.temp_topic:
        types[a.temp_topic] = "sensor_msgs/msg/Temperature"
    if a.extra_topic:
        name, _, kind = a.extra_topic.partition(":")
        types[name] = kind
    return types


def create_tables(db, layout):
    qos = "offered_qos_profiles TEXT NOT NULL"
    if layout == "iron":
        qos += ", type_description_hash TEXT NOT NULL"
    if layout != "foxy":
        db.execute("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)")
        db.execute("CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, "
                   "metadata TEXT NOT NULL)")
    db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
               "serialization_format TEXT NOT NULL, " + qos + ")")
    if layout == "iron":
        db.execute("CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, "
                   "encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL, "
                   "type_description_hash TEXT NOT NULL)")
    db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
               "timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
    db.execute("CREATE INDEX timestamp_idx ON messages (timestamp ASC)")
    if layout == "humble":
        db.execute("INSERT INTO schema VALUES (3, 'humble')")
    elif layout == "iron":
        db.execute("INSERT INTO schema VALUES (4, 'iron')")


def fake_hash(type_name):
    # A RIHS01 hash is 64 hex digits (SHA-256 of the type description); ours only has to look like
    # one, and to be the same on every run.
    return "RIHS01_" + hashlib.sha256(type_name.encode()).hexdigest()


def write_db(path, layout, types, batch):
    db = sqlite3.connect(path)
    db.execute("PRAGMA synchronous = OFF")  # a test bag: no fsync per file (a split of 1 000 files took 7 s)
    create_tables(db, layout)
    ids = {}
    for name, kind in types.items():
        cols = [name, kind, "cdr", QOS_TEXT] + ([fake_hash(kind)] if layout == "iron" else [])
        cur = db.execute("INSERT INTO topics(name, type, serialization_format, offered_qos_profiles%s) "
                         "VALUES (%s)" % (", type_description_hash" if layout == "iron" else "",
                                          ", ".join("?" * len(cols))), cols)
        ids[name] = cur.lastrowid
        if layout == "iron" and kind in DEFINITIONS and not db.execute(
                "SELECT 1 FROM message_definitions WHERE topic_type = ?", (kind,)).fetchone():
            db.execute("INSERT INTO message_definitions(topic_type, encoding, encoded_message_definition, "
                       "type_description_hash) VALUES (?, 'ros2msg', ?, ?)", (kind, DEFINITIONS[kind], fake_hash(kind)))
    db.executemany("INSERT INTO messages(timestamp, topic_id, data) VALUES (?, ?, ?)",
                   [(t, ids[topic], data) for t, topic, data in batch])
    db.commit()
    return db


def zstd_many(blobs):
    """Each blob as one zstd frame, through one run of the zstd tool (a process per message is slow)."""
    with tempfile.TemporaryDirectory() as d:
        names = []
        for k, b in enumerate(blobs):
            names.append(os.path.join(d, "%d" % k))
            with open(names[-1], "wb") as f:
                f.write(b)
        subprocess.run(["zstd", "-q", "-19"] + names, check=True)
        out = []
        for n in names:
            with open(n + ".zst", "rb") as f:
                out.append(f.read())
        return out


def yaml_str(s):
    return json.dumps(s)  # a JSON string is a YAML double-quoted scalar


def metadata_yaml(a, version, types, counts, files):
    """files: (relative path, first time, last time, message count)."""
    lines = ["rosbag2_bagfile_information:", "  version: %d" % version,
             "  storage_identifier: %s" % a.storage_id]
    start = min(f[1] for f in files)
    end = max(f[2] for f in files)
    lines += ["  duration:", "    nanoseconds: %d" % (end - start), "  starting_time:",
              "    nanoseconds_since_epoch: %d" % start, "  message_count: %d" % sum(counts.values()),
              "  topics_with_message_count:"]
    for name, kind in types.items():
        lines += ["    - topic_metadata:", "        name: %s" % name, "        type: %s" % kind,
                  "        serialization_format: cdr"]
        if version >= 9:
            lines += ["        offered_qos_profiles:", "          - history: keep_last", "            depth: 10",
                      "            reliability: reliable", "            durability: volatile"]
        else:
            lines += ["        offered_qos_profiles: %s" % yaml_str(QOS_TEXT)]
        if version >= 7:
            lines += ["        type_description_hash: %s" % fake_hash(kind)]
        lines += ["      message_count: %d" % counts.get(name, 0)]
    mode = {"none": "", "file": "FILE", "message": "MESSAGE"}[a.compression_mode]
    fmt = a.compression_format if a.compression_format is not None else ("zstd" if mode else "")
    lines += ["  compression_format: %s" % yaml_str(fmt), "  compression_mode: %s" % yaml_str(mode),
              "  relative_file_paths:"]
    lines += ["    - %s" % f[0] for f in files]
    if version >= 5:
        lines += ["  files:"]
        for path, first, last, n in files:
            lines += ["    - path: %s" % path, "      starting_time:", "        nanoseconds_since_epoch: %d" % first,
                      "      duration:", "        nanoseconds: %d" % (last - first), "      message_count: %d" % n]
    if version >= 6:
        lines += ["  custom_data: ~"]
    if version >= 8:
        lines += ["  ros_distro: %s" % a.layout]
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser()
    p.add_argument("csv")
    p.add_argument("out")
    p.add_argument("--layout", choices=["foxy", "humble", "iron"], default="humble")
    p.add_argument("--folder", action="store_true")
    p.add_argument("--split", type=int, default=0)
    p.add_argument("--compression-mode", choices=["none", "file", "message"], default="none")
    p.add_argument("--compression-format", default=None)
    p.add_argument("--zero-stamps", action="store_true")
    p.add_argument("--topic", default="/imu")
    p.add_argument("--extra-imu-topic", default="")
    p.add_argument("--extra-topic", default="")
    p.add_argument("--temp-topic", default="")
    p.add_argument("--big-endian", action="store_true")
    p.add_argument("--storage-id", default="sqlite3")
    p.add_argument("--metadata-version", type=int, default=0)
    p.add_argument("--t0", type=int, default=1700000000)
    a = p.parse_args()
    if not a.folder and (a.split or a.compression_mode == "file"):
        sys.exit("--split and --compression-mode file need --folder")
    types = topic_types(a)
    msgs = messages(a, read_csv(a.csv))
    if a.compression_mode == "message":
        msgs = [(t, topic, z) for (t, topic, _), z in zip(msgs, zstd_many([m[2] for m in msgs]))]
    if not a.folder:
        if os.path.exists(a.out):
            os.remove(a.out)
        write_db(a.out, a.layout, types, msgs).close()
        return
    os.makedirs(a.out, exist_ok=True)
    base = os.path.basename(os.path.normpath(a.out))
    per_file = a.split if a.split > 0 else len(msgs)
    version = a.metadata_version or {"foxy": 4, "humble": 5, "iron": 8}[a.layout]
    files = []
    for k in range(0, len(msgs), per_file):
        batch = msgs[k:k + per_file]
        name = "%s_%d.db3" % (base, len(files))
        path = os.path.join(a.out, name)
        db = write_db(path, a.layout, types, batch)
        if a.layout == "iron":  # rosbag2 (schema 4) keeps a copy of the bag's metadata in each file
            db.execute("INSERT INTO metadata(metadata_version, metadata) VALUES (?, ?)",
                       (version, "version: %d\nstorage_identifier: sqlite3\nrelative_file_paths:\n  - %s\n"
                        % (version, name)))
            db.commit()
        db.close()
        if a.compression_mode == "file":
            subprocess.run(["zstd", "-q", "--rm", "-o", path + ".zstd", path], check=True)
            name += ".zstd"
        files.append((name, batch[0][0], batch[-1][0], len(batch)))
    counts = {}
    for _, topic, _ in msgs:
        counts[topic] = counts.get(topic, 0) + 1
    with open(os.path.join(a.out, "metadata.yaml"), "w") as f:
        f.write(metadata_yaml(a, version, types, counts, files))


if __name__ == "__main__":
    main()
