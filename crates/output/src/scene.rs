//! Building blocks of Foxglove messages shared by every analysis's MCAP topics: timestamps,
//! colours, poses, line strips, spheres and `/log` entries.

use foxglove::messages::{
    Color, KeyValuePair, LinePrimitive, Log, Point3, Pose, Quaternion, SceneEntity,
    SpherePrimitive, Timestamp, Vector3,
};

/// Nanoseconds per second.
pub const NS_PER_S: u64 = 1_000_000_000;

/// A Foxglove timestamp `ns` nanoseconds after the log's origin.
pub fn timestamp(ns: u64) -> Option<Timestamp> {
    Some(Timestamp::new(
        (ns / NS_PER_S) as u32,
        (ns % NS_PER_S) as u32,
    ))
}

/// An RGBA colour (components 0–1).
pub fn rgba(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

/// The identity orientation at position `p`.
pub fn pose_at(p: [f64; 3]) -> Option<Pose> {
    Some(Pose {
        position: Some(Vector3 {
            x: p[0],
            y: p[1],
            z: p[2],
        }),
        orientation: Some(Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }),
    })
}

/// `key = value` metadata pairs.
pub fn metadata(pairs: &[(&str, String)]) -> Vec<KeyValuePair> {
    pairs
        .iter()
        .map(|(k, v)| KeyValuePair {
            key: (*k).to_string(),
            value: v.clone(),
        })
        .collect()
}

/// An empty scene entity at t = 0 in `frame`, locked to it, with `meta`.
fn entity(frame: &str, id: impl Into<String>, meta: Vec<KeyValuePair>) -> SceneEntity {
    SceneEntity {
        timestamp: timestamp(0),
        frame_id: frame.into(),
        id: id.into(),
        frame_locked: true,
        metadata: meta,
        ..Default::default()
    }
}

/// A scene entity at t = 0 in `frame`, locked to it, holding one polyline (2 px,
/// scale-invariant) through `points`.
pub fn line_strip_entity(
    frame: &str,
    id: impl Into<String>,
    points: &[[f64; 3]],
    color: Option<Color>,
    meta: Vec<KeyValuePair>,
) -> SceneEntity {
    SceneEntity {
        lines: vec![LinePrimitive {
            r#type: 0, // LINE_STRIP
            pose: pose_at([0.0, 0.0, 0.0]),
            thickness: 2.0,
            scale_invariant: true,
            points: points
                .iter()
                .map(|p| Point3 {
                    x: p[0],
                    y: p[1],
                    z: p[2],
                })
                .collect(),
            color,
            ..Default::default()
        }],
        ..entity(frame, id, meta)
    }
}

/// A scene entity at t = 0 in `frame` holding one sphere of `diameter` at `center`.
pub fn sphere_entity(
    frame: &str,
    id: impl Into<String>,
    center: [f64; 3],
    diameter: f64,
    color: Option<Color>,
    meta: Vec<KeyValuePair>,
) -> SceneEntity {
    SceneEntity {
        spheres: vec![SpherePrimitive {
            pose: pose_at(center),
            size: Some(Vector3 {
                x: diameter,
                y: diameter,
                z: diameter,
            }),
            color,
        }],
        ..entity(frame, id, meta)
    }
}

/// A `/log` message (`info` → level INFO, else WARNING).
pub fn log_message(t_ns: u64, info: bool, text: impl Into<String>) -> Log {
    Log {
        timestamp: timestamp(t_ns),
        level: if info { 2 } else { 3 },
        message: text.into(),
        name: "marsnet".into(),
        file: String::new(),
        line: 0,
    }
}
