// Writes a ROS 2 bag (MCAP, profile ros2) of the sensor inputs of a `stepaside sim` run with the
// reference TypeScript implementations only: the run's run.mcap is read with @mcap/core's
// McapIndexedReader and decoded with @foxglove/rosmsg2-serialization (its /livox/lidar
// PointCloud2 with per-point time and its /livox/imu), and the bag's records come from
// @mcap/core's McapWriter (zstd chunks from @foxglove/wasm-zstd, indexes, summary), every
// message's CDR bytes from rosmsg2-serialization's MessageWriter and the ros2msg schema texts
// below, written here from the .msg field lists. None of stepaside's MCAP or CDR writing is in
// the bag, so `stepaside replay` reading it checks our reader against theirs.
//
// The bag is what a MID360 on a robot records (../shared/reference/ros2-mcap.md, section 3):
//   /livox/lidar  livox_ros_driver2/msg/CustomMsg: timebase = header.stamp = the frame's start
//                 (absolute ns), offset_time = ns since it, reflectivity = the intensity
//   /livox/imu    sensor_msgs/msg/Imu: linear_acceleration in g (the Livox driver's quirk),
//                 no orientation (orientation_covariance[0] = -1)
// Sim time t is stamped T0 + t, T0 a whole second of wall-clock time; the log time is when the
// driver publishes (a frame when its last point is taken, a sample when it is measured).
//
// Usage: node write_bag.mjs RUN.mcap OUT.mcap [--accel-unit m/s^2|g] [--t0 SECONDS]
//   --accel-unit: the unit of the run's IMU (the scenario's imu.accel_in_g; default m/s^2)
// Exit status 1 on input it cannot convert.
import { open } from "node:fs/promises";
import { McapIndexedReader, McapWriter } from "@mcap/core";
import { FileHandleReadable, FileHandleWritable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import zstd from "@foxglove/wasm-zstd";

const kStandardGravity = 9.80665;
const kSeparator = "=".repeat(80);

const args = process.argv.slice(2);
const [run, out] = args;
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? args[at + 1] : fallback;
};
const t0 = BigInt(option("--t0", "1765800000"));
const accelUnit = option("--accel-unit", "m/s^2");
if (!run || !out || (accelUnit !== "m/s^2" && accelUnit !== "g")) {
  console.error("usage: node write_bag.mjs RUN.mcap OUT.mcap [--accel-unit m/s^2|g] [--t0 SECONDS]");
  process.exit(2);
}
const die = (why) => {
  console.error(`write_bag: ${why}`);
  process.exit(1);
};

const time = `${kSeparator}
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec`;
const header = `${kSeparator}
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
${time}`;
const customMsgSchema = `std_msgs/Header header
uint64 timebase
uint32 point_num
uint8 lidar_id
uint8[3] rsvd
CustomPoint[] points
${header}
${kSeparator}
MSG: livox_ros_driver2/CustomPoint
uint32 offset_time
float32 x
float32 y
float32 z
uint8 reflectivity
uint8 tag
uint8 line`;
const imuSchema = `std_msgs/Header header
geometry_msgs/Quaternion orientation
float64[9] orientation_covariance
geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance
geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance
${header}
${kSeparator}
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
${kSeparator}
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z`;
// What rosbag2 records for a best-effort sensor publisher (rmw_qos_profile_sensor_data).
const sensorQos = `- history: 1
  depth: 5
  reliability: 2
  durability: 2
  deadline:
    sec: 9223372036
    nsec: 854775807
  lifespan:
    sec: 9223372036
    nsec: 854775807
  liveliness: 1
  liveliness_lease_duration:
    sec: 9223372036
    nsec: 854775807
  avoid_ros_namespace_conventions: false`;

const billion = 1_000_000_000n;
const rosTime = (ns) => ({ sec: Number(ns / billion), nanosec: Number(ns % billion) });
const stampOf = (header) => BigInt(header.stamp.sec) * billion + BigInt(header.stamp.nanosec);

// A PointCloud2 with x, y, z, intensity, line and an absolute per-point time in ns
// ("timestamp", FLOAT64, the Livox driver's) as the driver's CustomPoints.
function customPoints(cloud, where) {
  const field = (name, datatype) => {
    const f = cloud.fields.find((x) => x.name === name);
    if (!f || f.datatype !== datatype) die(`${where}: no ${name} field of datatype ${datatype}`);
    return f.offset;
  };
  const [x, y, z, intensity] = ["x", "y", "z", "intensity"].map((n) => field(n, 7));
  const line = field("line", 2), timestamp = field("timestamp", 8);
  const n = cloud.width * cloud.height;
  if (cloud.is_bigendian || cloud.data.length < n * cloud.point_step) die(`${where}: data does not hold ${n} points`);
  const view = new DataView(cloud.data.buffer, cloud.data.byteOffset, cloud.data.byteLength);
  const stampNs = Number(stampOf(cloud.header));
  const points = new Array(n);
  let last = 0;
  for (let i = 0, at = 0; i < n; ++i, at += cloud.point_step) {
    const offset = Math.round(view.getFloat64(at + timestamp, true) - stampNs);
    if (!(offset >= 0 && offset <= 4294967295)) die(`${where}: point ${i} is not within 4.29 s after the stamp`);
    last = Math.max(last, offset);
    points[i] = {
      offset_time: offset,
      x: view.getFloat32(at + x, true),
      y: view.getFloat32(at + y, true),
      z: view.getFloat32(at + z, true),
      reflectivity: Math.min(255, Math.max(0, Math.round(view.getFloat32(at + intensity, true)))),
      tag: 0,
      line: view.getUint8(at + line),
    };
  }
  return { points, last: BigInt(last) };
}

const inputHandle = await open(run, "r");
const input = await McapIndexedReader.Initialize({
  readable: new FileHandleReadable(inputHandle),
  decompressHandlers: await loadDecompressHandlers(),
});
const readers = new Map();  // channel id -> MessageReader from the file's own schema
for (const [id, channel] of input.channelsById) {
  const schema = input.schemasById.get(channel.schemaId);
  if (schema?.encoding === "ros2msg" && ["/livox/lidar", "/livox/imu"].includes(channel.topic))
    readers.set(id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
}
if (readers.size !== 2) die(`${run}: expected ros2msg channels /livox/lidar and /livox/imu`);

const customWriter = new MessageWriter(parse(customMsgSchema, { ros2: true }));
const imuWriter = new MessageWriter(parse(imuSchema, { ros2: true }));
const toG = accelUnit === "g" ? 1 : 1 / kStandardGravity;
const noCovariance = new Array(9).fill(0);
const messages = [];  // {topic, logTime, data}, then sorted by log time as a recorder receives them
for await (const m of input.readMessages({ topics: ["/livox/lidar", "/livox/imu"], validateCrcs: true })) {
  const msg = readers.get(m.channelId).readMessage(m.data);
  const where = `${run} #${m.sequence}`;
  const ns = t0 * billion + stampOf(msg.header);
  if (input.channelsById.get(m.channelId).topic === "/livox/lidar") {
    const { points, last } = customPoints(msg, where);
    const data = customWriter.writeMessage({
      header: { stamp: rosTime(ns), frame_id: "livox_frame" },
      timebase: ns,
      point_num: points.length,
      lidar_id: 0,
      rsvd: [0, 0, 0],
      points,
    });
    messages.push({ topic: "/livox/lidar", logTime: ns + last, data });
  } else {
    const a = msg.linear_acceleration;
    const data = imuWriter.writeMessage({
      header: { stamp: rosTime(ns), frame_id: "livox_imu" },
      orientation: { x: 0, y: 0, z: 0, w: 1 },
      orientation_covariance: [-1, 0, 0, 0, 0, 0, 0, 0, 0],
      angular_velocity: msg.angular_velocity,
      angular_velocity_covariance: noCovariance,
      linear_acceleration: { x: a.x * toG, y: a.y * toG, z: a.z * toG },
      linear_acceleration_covariance: noCovariance,
    });
    messages.push({ topic: "/livox/imu", logTime: ns, data });
  }
}
await inputHandle.close();
if (!messages.some((m) => m.topic === "/livox/lidar")) die(`${run}: no LiDAR frame`);
// Stable: a frame and a sample logged in the same ns keep their order in the run.
messages.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0));

await zstd.isLoaded;
const handle = await open(out, "w");
const writer = new McapWriter({
  writable: new FileHandleWritable(handle),
  chunkSize: 4 * 1024 * 1024,
  compressChunk: (chunk) => ({ compression: "zstd", compressedData: zstd.compress(chunk, 3) }),
});
await writer.start({ profile: "ros2", library: "stepaside tests/node/write_bag.mjs (@mcap/core)" });
const encoder = new TextEncoder();
const channels = {};
for (const [topic, name, text] of [
  ["/livox/lidar", "livox_ros_driver2/msg/CustomMsg", customMsgSchema],
  ["/livox/imu", "sensor_msgs/msg/Imu", imuSchema],
]) {
  const schemaId = await writer.registerSchema({ name, encoding: "ros2msg", data: encoder.encode(text) });
  channels[topic] = await writer.registerChannel({
    schemaId,
    topic,
    messageEncoding: "cdr",
    metadata: new Map([["offered_qos_profiles", sensorQos]]),
  });
}
const sequence = {};
for (const m of messages) {
  sequence[m.topic] = (sequence[m.topic] ?? 0) + 1;
  await writer.addMessage({
    channelId: channels[m.topic],
    sequence: sequence[m.topic],
    logTime: m.logTime,
    publishTime: m.logTime,
    data: m.data,
  });
}
await writer.end();
await handle.close();
console.log(`${out}: ${sequence["/livox/lidar"]} CustomMsg frames, ${sequence["/livox/imu"] ?? 0} Imu samples`);
