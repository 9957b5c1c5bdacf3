// The ROS 2 (Jazzy) .msg texts of the messages tec-bag reads, and rosbag2's full schema text
// of a type, shared by tests/ros2/make_fixtures.mjs (the test fixtures) and
// bench/ros2_from_ros1.mjs (the benchmark's bags).

// ---------------------------------------------------------------------------
// Message definitions, as the ROS 2 (Jazzy) interface packages ship them.
// ---------------------------------------------------------------------------
export const MSG = {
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
  "std_msgs/Header": `# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
`,
  "sensor_msgs/JointState": `# This is a message that holds data to describe the state of a set of torque controlled joints.
#
# The state of each joint (revolute or prismatic) is defined by:
#  * the position of the joint (rad or m),
#  * the velocity of the joint (rad/s or m/s) and
#  * the effort that is applied in the joint (Nm or N).
#
# Each joint is uniquely identified by its name
# The header specifies the time at which the joint states were recorded. All the joint states
# in one message have to be recorded at the same time.
#
# This message consists of a multiple arrays, one for each part of the joint state.
# The goal is to make each of the fields optional. When e.g. your joints have no
# effort associated with them, you can leave the effort array empty.
#
# All arrays in this message should have the same size, or be empty.
# This is the only way to uniquely associate the joint name with the correct
# states.

std_msgs/Header header

string[] name
float64[] position
float64[] velocity
float64[] effort
`,
  "geometry_msgs/WrenchStamped": `# A wrench with reference coordinate frame and timestamp
std_msgs/Header header
Wrench wrench
`,
  "geometry_msgs/Wrench": `# This represents force in free space, separated into
# its linear and angular parts.
Vector3  force
Vector3  torque
`,
  "geometry_msgs/Vector3": `# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a trasform is applied to a vector only
# the rotational component is applied.

float64 x
float64 y
float64 z
`,
  "sensor_msgs/PointCloud2": `# This message holds a collection of N-dimensional points, which may
# contain additional information such as normals, intensity, etc. The
# point data is stored as a binary blob, its layout described by the
# contents of the "fields" array.

# The point cloud data may be organized 2d (image-like) or 1d (unordered).
# Point clouds organized as 2d images may be produced by camera depth sensors
# such as stereo or time-of-flight.

# Time of sensor data acquisition, and the coordinate frame ID (for 3d points).
std_msgs/Header header

# 2D structure of the point cloud. If the cloud is unordered, height is
# 1 and width is the length of the point cloud.
uint32 height
uint32 width

# Describes the channels and their layout in the binary data blob.
PointField[] fields

bool    is_bigendian # Is this data bigendian?
uint32  point_step   # Length of a point in bytes
uint32  row_step     # Length of a row in bytes
uint8[] data         # Actual point data, size is (row_step*height)

bool is_dense        # True if there are no invalid points
`,
  "sensor_msgs/PointField": `# This message holds the description of one point entry in the
# PointCloud2 message format.
uint8 INT8    = 1
uint8 UINT8   = 2
uint8 INT16   = 3
uint8 UINT16  = 4
uint8 INT32   = 5
uint8 UINT32  = 6
uint8 FLOAT32 = 7
uint8 FLOAT64 = 8

# Common PointField names are x, y, z, intensity, rgb, rgba
string name      # Name of field
uint32 offset    # Offset from start of point struct
uint8  datatype  # Datatype enumeration, see above
uint32 count     # How many elements in the field
`,
};

// Same algorithm as rosbag2_cpp LocalMessageDefinitionSource::get_full_text():
// root text, then for each dependency (std::set order = sorted, depth first, each
// type once) "\n" + 80 '=' + "\nMSG: <type as written, pkg/Name>\n" + its text.
const PRIMITIVES = new Set(["bool", "byte", "char", "float32", "float64", "int8", "uint8",
  "int16", "uint16", "int32", "uint32", "int64", "uint64", "string"]);
function deps(text, pkg) {
  const out = new Set();
  const re = /(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+/g;
  for (const m of text.matchAll(re)) {
    const t = m[1];
    if (PRIMITIVES.has(t)) continue;
    out.add(t.includes("/") ? t : `${pkg}/${t}`);
  }
  return [...out].sort();
}
// rootType: pkg/msg/Name or pkg/Name.
export function fullText(rootType) {
  const parts = rootType.split("/");
  const pkg = parts[0], name = parts[parts.length - 1];
  const seen = new Set();
  const rec = (type) => {
    const text = MSG[type];
    if (text === undefined) throw new Error(`no definition for ${type}`);
    let result = text;
    for (const d of deps(text, type.split("/")[0])) {
      if (seen.has(d)) continue;
      seen.add(d);
      result += "\n" + "=".repeat(80) + "\n" + `MSG: ${d}\n` + rec(d);
    }
    return result;
  };
  return rec(`${pkg}/${name}`);
}
