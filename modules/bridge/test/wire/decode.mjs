// An independent check of the bridge's wire: samples captured off DDS (rtlplan-dds-peer
// --capture, one JSON line each) decoded by npm's @foxglove/rosmsg2-serialization against
// ROS 2's own message definitions (below, as the .msg files say them), compared field by
// field with what Cyclone DDS decoded; topic and type names checked against ROS 2's
// rules (rt/ + a ROS name; pkg::msg::dds_::Name_); XCDR1 little endian, as ROS 2 writes.
//
//   node decode.mjs CAPTURE.jsonl [--expect TYPE=N ...]
//
// Exit status 0 when every sample decodes equal and each --expect type has at least N
// samples; 1 otherwise, with each difference printed.
import { readFileSync } from "node:fs";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

// ROS 2's message definitions (common_interfaces, rcl_interfaces), dependencies after.
const Time = "int32 sec\nuint32 nanosec";
const Header = "builtin_interfaces/Time stamp\nstring frame_id";
const Point = "float64 x\nfloat64 y\nfloat64 z";
const Vector3 = "float64 x\nfloat64 y\nfloat64 z";
const Quaternion = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1";
const Pose = "Point position\nQuaternion orientation";
const Twist = "Vector3 linear\nVector3 angular";
const Wrench = "Vector3 force\nVector3 torque";
const deps = {
  "builtin_interfaces/Time": Time,
  "std_msgs/Header": Header,
  "geometry_msgs/Point": Point,
  "geometry_msgs/Vector3": Vector3,
  "geometry_msgs/Quaternion": Quaternion,
  "geometry_msgs/Pose": Pose,
  "geometry_msgs/Twist": Twist,
  "geometry_msgs/Wrench": Wrench,
};
const top = {
  Bool: ["std_msgs/Bool", "bool data", []],
  String: ["std_msgs/String", "string data", []],
  PointStamped: ["geometry_msgs/PointStamped", "std_msgs/Header header\nPoint point",
    ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Point"]],
  PoseStamped: ["geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose",
    ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose", "geometry_msgs/Point",
      "geometry_msgs/Quaternion"]],
  TwistStamped: ["geometry_msgs/TwistStamped", "std_msgs/Header header\nTwist twist",
    ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Twist", "geometry_msgs/Vector3"]],
  WrenchStamped: ["geometry_msgs/WrenchStamped", "std_msgs/Header header\nWrench wrench",
    ["std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Wrench", "geometry_msgs/Vector3"]],
  JointState: ["sensor_msgs/JointState",
    "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort",
    ["std_msgs/Header", "builtin_interfaces/Time"]],
};

const readers = {};
function readerFor(type) {
  if (!readers[type]) {
    const [, text, needs] = top[type];
    const full = [text, ...needs.map((n) => `MSG: ${n}\n${deps[n]}`)].join(
      "\n================================================================================\n");
    readers[type] = new MessageReader(parse(full, { ros2: true }));
  }
  return readers[type];
}

// rt + a ROS name: absolute, tokens of [A-Za-z0-9_] not starting with a digit.
function topicProblem(topic) {
  if (!topic.startsWith("rt/")) return "does not start with rt/";
  const tokens = topic.slice(2).split("/").slice(1);
  for (const t of tokens) {
    if (!/^[A-Za-z_][A-Za-z0-9_]*$/.test(t)) return `has the token '${t}'`;
  }
  return "";
}

// pkg/Name → pkg::msg::dds_::Name_
function ddsTypeName(rosType) {
  const [pkg, name] = rosType.split("/");
  return `${pkg}::msg::dds_::${name}_`;
}

function plain(v) {
  if (ArrayBuffer.isView(v)) return Array.from(v);
  if (Array.isArray(v)) return v.map(plain);
  if (v !== null && typeof v === "object") {
    const o = {};
    for (const k of Object.keys(v)) o[k] = plain(v[k]);
    return o;
  }
  return v;
}

function diff(a, b, path, out) {
  if (Array.isArray(a) || Array.isArray(b)) {
    if (!Array.isArray(a) || !Array.isArray(b) || a.length !== b.length) {
      out.push(`${path}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`);
      return;
    }
    a.forEach((x, i) => diff(x, b[i], `${path}[${i}]`, out));
    return;
  }
  if (a !== null && typeof a === "object") {
    const keys = new Set([...Object.keys(a), ...Object.keys(b ?? {})]);
    for (const k of keys) diff(a[k], b?.[k], `${path}.${k}`, out);
    return;
  }
  if (a !== b) out.push(`${path}: foxglove ${JSON.stringify(a)} vs cyclone ${JSON.stringify(b)}`);
}

const [file, ...rest] = process.argv.slice(2);
const expect = {};
for (let i = 0; i < rest.length; i++) {
  if (rest[i] === "--expect") {
    const [t, n] = rest[++i].split("=");
    expect[t] = Number(n);
  }
}
const lines = readFileSync(file, "utf8").split("\n").filter((l) => l.trim() !== "");
const problems = [];
const seen = {};
for (const [i, line] of lines.entries()) {
  const s = JSON.parse(line);
  const where = `sample ${i + 1} on ${s.topic}`;
  const why = topicProblem(s.topic);
  if (why) problems.push(`${where}: topic ${why}`);
  const want = ddsTypeName(top[s.type][0]);
  if (s.writer_type_name !== want)
    problems.push(`${where}: the writer announced type '${s.writer_type_name}', ROS 2 names it '${want}'`);
  const bytes = Buffer.from(s.cdr, "hex");
  // Encapsulation: CDR_LE (XCDR1, plain), options 0.
  if (bytes[0] !== 0x00 || bytes[1] !== 0x01)
    problems.push(`${where}: encapsulation ${bytes.subarray(0, 2).toString("hex")}, not CDR_LE (0001)`);
  let decoded;
  try {
    decoded = plain(readerFor(s.type).readMessage(bytes));
  } catch (e) {
    problems.push(`${where}: @foxglove cannot decode it: ${e.message}`);
    continue;
  }
  const out = [];
  diff(decoded, s.cyclone, s.type, out);
  for (const d of out) problems.push(`${where}: ${d}`);
  seen[s.type] = (seen[s.type] ?? 0) + 1;
}
for (const [t, n] of Object.entries(expect)) {
  if ((seen[t] ?? 0) < n) problems.push(`${t}: ${seen[t] ?? 0} samples, expected at least ${n}`);
}
for (const p of problems) console.log(p);
const summary = Object.entries(seen).map(([t, n]) => `${n} ${t}`).join(", ");
console.log(`${lines.length} samples (${summary}) decoded by @foxglove/rosmsg2-serialization: ` +
  (problems.length === 0 ? "every field equal to Cyclone DDS's decoding" : `${problems.length} problems`));
process.exit(problems.length === 0 ? 0 : 1);
