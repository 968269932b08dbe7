//! Foxglove's well-known message schemas in their JSON encoding (the subset we write), and
//! the JSON Schemas that name them to Foxglove.
//!
//! Field names, nesting and enum values follow Foxglove's schema reference
//! (<https://docs.foxglove.dev/docs/sdk/schemas>: FrameTransform(s), SceneUpdate, SceneEntity,
//! ArrowPrimitive, CubePrimitive, CylinderPrimitive, TriangleListPrimitive, Log); Foxglove
//! recognises a channel by the schema *name* (`foxglove.SceneUpdate`, …) with schema encoding
//! `jsonschema` and message encoding `json`. Times are `{sec, nsec}`; every primitive list
//! of a SceneEntity is always present (empty when unused), as the reference lists them all.

use serde::Serialize;
use serde_json::{Value, json};

/// A time or duration as Foxglove encodes it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds past `sec`.
    pub nsec: u32,
}

impl Time {
    /// From simulated seconds (≥ 0).
    pub fn from_secs(t: f64) -> Self {
        let ns = (t.max(0.0) * 1e9).round() as u64;
        Self {
            sec: (ns / 1_000_000_000) as u32,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }

    /// As nanoseconds (MCAP log time).
    pub fn nanos(self) -> u64 {
        u64::from(self.sec) * 1_000_000_000 + u64::from(self.nsec)
    }
}

/// A 3-vector, m (or a direction).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<[f64; 3]> for Vector3 {
    fn from([x, y, z]: [f64; 3]) -> Self {
        Self { x, y, z }
    }
}

/// A unit quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl From<[f64; 4]> for Quaternion {
    fn from([x, y, z, w]: [f64; 4]) -> Self {
        Self { x, y, z, w }
    }
}

impl Default for Quaternion {
    fn default() -> Self {
        Self {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// A pose: position, m, and orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Pose {
    /// Position, m.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// An RGBA colour, each channel in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha.
    pub a: f64,
}

impl Color {
    /// From 8-bit channels (rounded to 1e-3, which keeps every 8-bit level apart and the JSON short).
    pub fn rgba8([r, g, b, a]: [u8; 4]) -> Self {
        let c = |v: u8| (f64::from(v) / 255.0 * 1e3).round() / 1e3;
        Self {
            r: c(r),
            g: c(g),
            b: c(b),
            a: c(a),
        }
    }
}

/// `foxglove.FrameTransform`: the pose of `child_frame_id` in `parent_frame_id`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransform {
    /// Time of the transform.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: String,
    /// Child frame.
    pub child_frame_id: String,
    /// Translation of the child's origin in the parent, m.
    pub translation: Vector3,
    /// Rotation of the child in the parent.
    pub rotation: Quaternion,
}

/// `foxglove.FrameTransforms`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransforms {
    /// The transforms.
    pub transforms: Vec<FrameTransform>,
}

/// `foxglove.ArrowPrimitive`: an arrow along its pose's +x.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Arrow {
    /// Tail position and direction (+x).
    pub pose: Pose,
    /// Shaft length, m.
    pub shaft_length: f64,
    /// Shaft diameter, m.
    pub shaft_diameter: f64,
    /// Head length, m.
    pub head_length: f64,
    /// Head diameter, m.
    pub head_diameter: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CubePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cube {
    /// Centre and orientation.
    pub pose: Pose,
    /// Edge lengths, m.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive`: axis along its pose's z.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cylinder {
    /// Centre and orientation.
    pub pose: Pose,
    /// Bounding-box size (diameter, diameter, length), m.
    pub size: Vector3,
    /// Bottom face scale (1 = full diameter).
    pub bottom_scale: f64,
    /// Top face scale.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.TriangleListPrimitive` with indexed vertices and per-vertex colours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Triangles {
    /// Frame of the points.
    pub pose: Pose,
    /// Vertices, m.
    pub points: Vec<Vector3>,
    /// Colour when `colors` is empty.
    pub color: Color,
    /// Per-vertex colours.
    pub colors: Vec<Color>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
}

/// `foxglove.SceneEntity` (the primitive lists we do not use are sent empty).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntity {
    /// Time of the entity.
    pub timestamp: Time,
    /// Frame its primitives are given in.
    pub frame_id: String,
    /// Identifier: an entity replaces the previous one with the same id.
    pub id: String,
    /// How long it stays (0: until replaced).
    pub lifetime: Time,
    /// Whether it moves with its frame after its timestamp.
    pub frame_locked: bool,
    /// Key–value metadata (unused, empty).
    pub metadata: Vec<Value>,
    /// Arrows.
    pub arrows: Vec<Arrow>,
    /// Cubes.
    pub cubes: Vec<Cube>,
    /// Spheres (unused).
    pub spheres: Vec<Value>,
    /// Cylinders.
    pub cylinders: Vec<Cylinder>,
    /// Lines (unused).
    pub lines: Vec<Value>,
    /// Triangle lists.
    pub triangles: Vec<Triangles>,
    /// Texts (unused).
    pub texts: Vec<Value>,
    /// Models (unused).
    pub models: Vec<Value>,
}

impl SceneEntity {
    /// An empty entity `id` in `frame_id` at `timestamp`.
    pub fn new(timestamp: Time, frame_id: &str, id: &str) -> Self {
        Self {
            timestamp,
            frame_id: frame_id.into(),
            id: id.into(),
            lifetime: Time::default(),
            frame_locked: true,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
        }
    }
}

/// `foxglove.SceneUpdate`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneUpdate {
    /// Deletions (unused, empty).
    pub deletions: Vec<Value>,
    /// Entities added or replaced.
    pub entities: Vec<SceneEntity>,
}

/// `foxglove.Log` severity INFO.
pub const LOG_INFO: u8 = 2;

/// `foxglove.Log`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Log {
    /// Time of the message.
    pub timestamp: Time,
    /// Severity (1 debug, 2 info, 3 warning, 4 error, 5 fatal).
    pub level: u8,
    /// The text.
    pub message: String,
    /// Source name.
    pub name: String,
    /// Source file (empty).
    pub file: String,
    /// Source line (0).
    pub line: u32,
}

fn time_schema() -> Value {
    json!({"type": "object", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}})
}

fn xyz_schema(w: bool) -> Value {
    let mut p = serde_json::Map::new();
    for k in ["x", "y", "z"] {
        p.insert(k.into(), json!({"type": "number"}));
    }
    if w {
        p.insert("w".into(), json!({"type": "number"}));
    }
    json!({"type": "object", "properties": p})
}

fn color_schema() -> Value {
    json!({"type": "object", "properties": {
        "r": {"type": "number"}, "g": {"type": "number"},
        "b": {"type": "number"}, "a": {"type": "number"}}})
}

fn pose_schema() -> Value {
    json!({"type": "object", "properties": {
        "position": xyz_schema(false), "orientation": xyz_schema(true)}})
}

fn frame_transform_schema() -> Value {
    json!({"type": "object", "title": "foxglove.FrameTransform", "properties": {
        "timestamp": time_schema(),
        "parent_frame_id": {"type": "string"},
        "child_frame_id": {"type": "string"},
        "translation": xyz_schema(false),
        "rotation": xyz_schema(true)}})
}

/// JSON Schema of `foxglove.FrameTransforms`.
pub fn frame_transforms_schema() -> Value {
    json!({"type": "object", "title": "foxglove.FrameTransforms",
        "properties": {"transforms": {"type": "array", "items": frame_transform_schema()}}})
}

/// JSON Schema of `foxglove.SceneUpdate`.
pub fn scene_update_schema() -> Value {
    let list = |item: Value| json!({"type": "array", "items": item});
    let arrow = json!({"type": "object", "properties": {
        "pose": pose_schema(), "shaft_length": {"type": "number"},
        "shaft_diameter": {"type": "number"}, "head_length": {"type": "number"},
        "head_diameter": {"type": "number"}, "color": color_schema()}});
    let cube = json!({"type": "object", "properties": {
        "pose": pose_schema(), "size": xyz_schema(false), "color": color_schema()}});
    let cylinder = json!({"type": "object", "properties": {
        "pose": pose_schema(), "size": xyz_schema(false),
        "bottom_scale": {"type": "number"}, "top_scale": {"type": "number"},
        "color": color_schema()}});
    let triangles = json!({"type": "object", "properties": {
        "pose": pose_schema(), "points": list(xyz_schema(false)), "color": color_schema(),
        "colors": list(color_schema()), "indices": list(json!({"type": "integer", "minimum": 0}))}});
    let any = json!({"type": "object"});
    let entity = json!({"type": "object", "properties": {
        "timestamp": time_schema(), "frame_id": {"type": "string"}, "id": {"type": "string"},
        "lifetime": time_schema(), "frame_locked": {"type": "boolean"},
        "metadata": list(json!({"type": "object", "properties": {
            "key": {"type": "string"}, "value": {"type": "string"}}})),
        "arrows": list(arrow), "cubes": list(cube), "spheres": list(any.clone()),
        "cylinders": list(cylinder), "lines": list(any.clone()), "triangles": list(triangles),
        "texts": list(any.clone()), "models": list(any)}});
    let deletion = json!({"type": "object", "properties": {
        "timestamp": time_schema(), "type": {"type": "integer", "enum": [0, 1]},
        "id": {"type": "string"}}});
    json!({"type": "object", "title": "foxglove.SceneUpdate", "properties": {
        "deletions": list(deletion), "entities": list(entity)}})
}

/// `foxglove.NumericType` FLOAT32 (a little-endian IEEE 754 single).
pub const FLOAT32: u8 = 7;

/// `foxglove.PackedElementField`: one field of every packed point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackedElementField {
    /// Field name (`x`, `y`, `z` place the point; others can colour it).
    pub name: String,
    /// Byte offset within a point.
    pub offset: u32,
    /// `foxglove.NumericType` of the field.
    #[serde(rename = "type")]
    pub numeric_type: u8,
}

/// `foxglove.PointCloud`: points packed `point_stride` bytes apart in `data`, which JSON
/// carries as base64.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointCloud {
    /// Time of the cloud.
    pub timestamp: Time,
    /// Frame the points are given in.
    pub frame_id: String,
    /// Origin of the points in that frame.
    pub pose: Pose,
    /// Bytes per point.
    pub point_stride: u32,
    /// The fields of each point.
    pub fields: Vec<PackedElementField>,
    /// The packed points.
    #[serde(serialize_with = "base64_bytes")]
    pub data: Vec<u8>,
}

fn base64_bytes<S: serde::Serializer>(data: &[u8], s: S) -> Result<S::Ok, S::Error> {
    use base64::Engine as _;
    s.serialize_str(&base64::engine::general_purpose::STANDARD.encode(data))
}

impl PointCloud {
    /// A cloud in `frame_id` of f32 fields `names`, one point per item of `points`.
    pub fn float32<const N: usize>(
        timestamp: Time,
        frame_id: &str,
        names: [&str; N],
        points: impl Iterator<Item = [f32; N]>,
    ) -> Self {
        let fields = names
            .iter()
            .enumerate()
            .map(|(k, n)| PackedElementField {
                name: (*n).into(),
                offset: 4 * k as u32,
                numeric_type: FLOAT32,
            })
            .collect();
        let data = points
            .flat_map(|p| p.into_iter().flat_map(f32::to_le_bytes))
            .collect();
        Self {
            timestamp,
            frame_id: frame_id.into(),
            pose: Pose::default(),
            point_stride: 4 * N as u32,
            fields,
            data,
        }
    }
}

/// JSON Schema of `foxglove.PointCloud`.
pub fn point_cloud_schema() -> Value {
    json!({"type": "object", "title": "foxglove.PointCloud", "properties": {
        "timestamp": time_schema(), "frame_id": {"type": "string"}, "pose": pose_schema(),
        "point_stride": {"type": "integer", "minimum": 0},
        "fields": {"type": "array", "items": {"type": "object", "properties": {
            "name": {"type": "string"}, "offset": {"type": "integer", "minimum": 0},
            "type": {"type": "integer", "minimum": 0, "maximum": 8}}}},
        "data": {"type": "string", "contentEncoding": "base64"}}})
}

/// JSON Schema of `foxglove.Log`.
pub fn log_schema() -> Value {
    json!({"type": "object", "title": "foxglove.Log", "properties": {
        "timestamp": time_schema(),
        "level": {"type": "integer", "enum": [0, 1, 2, 3, 4, 5]},
        "message": {"type": "string"}, "name": {"type": "string"},
        "file": {"type": "string"}, "line": {"type": "integer", "minimum": 0}}})
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_splits_seconds_and_nanoseconds() {
        let t = Time::from_secs(12.345_678_9);
        assert_eq!((t.sec, t.nsec), (12, 345_678_900));
        assert_eq!(t.nanos(), 12_345_678_900);
        assert_eq!(Time::from_secs(-1.0), Time::default());
    }

    #[test]
    fn scene_entity_sends_every_primitive_list() {
        let e = serde_json::to_value(SceneEntity::new(Time::default(), "world", "hull")).unwrap();
        let schema = scene_update_schema();
        let fields = &schema["properties"]["entities"]["items"]["properties"];
        for (k, _) in fields.as_object().unwrap() {
            assert!(e.get(k).is_some(), "entity lacks {k}");
        }
    }
}
