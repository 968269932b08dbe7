//! Loading a URDF four-track vehicle and its sidecar into a typed [`Vehicle`].
//!
//! The URDF holds the rigid bodies: a root hull link and four track-module links, each the
//! child of a revolute pitch joint about the lateral (y) axis. URDF has no place for track
//! data, and urdf-rs drops unknown elements, so the file names its sidecar in an element
//! `<uatv_tracks file="NAME.tracks.toml"/>` (urdfdom's `check_urdf` ignores unknown elements),
//! which is read here with a plain text scan.

use std::path::{Path, PathBuf};

use crate::sidecar::Sidecar;

/// Everything that can be wrong with a vehicle file; each names the file and the element.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The file cannot be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is malformed or a value is out of range.
    #[error("{path}: {element}: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The element or field, e.g. `<link name="hull"><inertial><mass>`.
        element: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

/// Mass properties of one link, SI, in the link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the link frame, m.
    pub com_m: [f64; 3],
    /// Principal moments (ixx, iyy, izz) about the centre of mass, kg·m² (products must be 0).
    pub inertia_kg_m2: [f64; 3],
}

/// A link's visual geometry as a box in the link frame (what recorders draw).
///
/// URDF `<box>` is taken as is; `<cylinder>`, `<capsule>` and `<sphere>` become their bounding
/// boxes (a cylinder's axis is the link's z, per the URDF spec); `<mesh>` files are not read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisualBox {
    /// Box centre in the link frame, m.
    pub origin_m: [f64; 3],
    /// Box orientation as roll, pitch, yaw about fixed x, y, z (URDF convention), rad.
    pub rpy_rad: [f64; 3],
    /// Full edge lengths (x, y, z), m.
    pub size_m: [f64; 3],
}

fn visual_boxes(link: &urdf_rs::Link) -> Vec<VisualBox> {
    link.visual
        .iter()
        .filter_map(|v| {
            let size_m = match &v.geometry {
                urdf_rs::Geometry::Box { size } => **size,
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    [2.0 * radius, 2.0 * radius, *length]
                }
                urdf_rs::Geometry::Capsule { radius, length } => {
                    [2.0 * radius, 2.0 * radius, length + 2.0 * radius]
                }
                urdf_rs::Geometry::Sphere { radius } => [2.0 * radius; 3],
                urdf_rs::Geometry::Mesh { .. } => return None,
            };
            Some(VisualBox {
                origin_m: *v.origin.xyz,
                rpy_rad: *v.origin.rpy,
                size_m,
            })
        })
        .collect()
}

/// Which side of the hull a track runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// +y.
    Left,
    /// −y.
    Right,
}

/// One track module: a rigid body pitching about a lateral pivot on the hull.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackModule {
    /// Link name.
    pub name: String,
    /// Side of the hull (from the sign of the pivot's y).
    pub side: Side,
    /// Pivot position in the hull frame, m.
    pub pivot_m: [f64; 3],
    /// Pitch limits (lower, upper), rad.
    pub pitch_limits_rad: (f64, f64),
    /// Mass properties in the module frame (origin at the pivot).
    pub inertial: Inertial,
    /// Visual geometry in the module frame.
    pub visuals: Vec<VisualBox>,
}

impl TrackModule {
    /// The name used in messages, recordings and plots: the link name without its `track_`
    /// prefix (`track_fl` → `fl`).
    pub fn label(&self) -> &str {
        self.name.strip_prefix("track_").unwrap_or(&self.name)
    }
}

/// A loaded vehicle: hull, four track modules and the sidecar data.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Robot name from the URDF.
    pub name: String,
    /// The URDF file it came from.
    pub path: PathBuf,
    /// Hull mass properties in the hull frame.
    pub hull: Inertial,
    /// Hull visual geometry in the hull frame.
    pub hull_visuals: Vec<VisualBox>,
    /// The track modules, in URDF order.
    pub tracks: Vec<TrackModule>,
    /// Track, grouser and drivetrain data.
    pub sidecar: Sidecar,
}

impl Vehicle {
    /// Total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.hull.mass_kg + self.tracks.iter().map(|t| t.inertial.mass_kg).sum::<f64>()
    }

    /// Loads and validates a URDF and the sidecar it names.
    pub fn load(path: &Path) -> Result<Self, VehicleError> {
        let text = read(path)?;
        let invalid = |element: &str, message: String| VehicleError::Invalid {
            path: path.to_path_buf(),
            element: element.to_string(),
            message,
        };
        let robot =
            urdf_rs::read_from_string(&text).map_err(|e| invalid("<robot>", e.to_string()))?;
        let child_of = |link: &str| robot.joints.iter().find(|j| j.child.link == link);
        let roots: Vec<_> = robot
            .links
            .iter()
            .filter(|l| child_of(&l.name).is_none())
            .collect();
        let [hull] = roots.as_slice() else {
            return Err(invalid(
                "<robot>",
                format!("needs exactly one root (hull) link, found {}", roots.len()),
            ));
        };
        let hull_inertial =
            inertial(&hull.name, &hull.inertial).map_err(|m| invalid(&link_el(&hull.name), m))?;
        let mut tracks = Vec::new();
        for link in robot.links.iter().filter(|l| l.name != hull.name) {
            let joint = child_of(&link.name).expect("non-root links have a parent joint");
            let el = format!("<joint name=\"{}\">", joint.name);
            if joint.parent.link != hull.name {
                return Err(invalid(
                    &el,
                    format!("parent must be the hull link '{}'", hull.name),
                ));
            }
            if !matches!(joint.joint_type, urdf_rs::JointType::Revolute) {
                return Err(invalid(
                    &el,
                    "must be type=\"revolute\" (track pitch)".into(),
                ));
            }
            let a = *joint.axis.xyz;
            if (a[0].abs() + a[2].abs()) > 1e-9 || (a[1].abs() - 1.0).abs() > 1e-9 {
                return Err(invalid(
                    &format!("{el}<axis>"),
                    format!("must be 0 1 0 (pitch about y), got {a:?}"),
                ));
            }
            if joint.origin.rpy.iter().any(|r| r.abs() > 1e-12) {
                return Err(invalid(
                    &format!("{el}<origin>"),
                    "rpy must be 0 0 0".into(),
                ));
            }
            let (lo, hi) = (joint.limit.lower, joint.limit.upper);
            if !(lo < 0.0 && hi > 0.0 && hi - lo < std::f64::consts::PI) {
                return Err(invalid(
                    &format!("{el}<limit>"),
                    format!("need lower < 0 < upper, span < π rad, got {lo}..{hi}"),
                ));
            }
            let pivot = *joint.origin.xyz;
            if pivot[1] == 0.0 {
                return Err(invalid(
                    &format!("{el}<origin>"),
                    "y must be non-zero (left > 0, right < 0)".into(),
                ));
            }
            tracks.push(TrackModule {
                name: link.name.clone(),
                side: if pivot[1] > 0.0 {
                    Side::Left
                } else {
                    Side::Right
                },
                pivot_m: pivot,
                pitch_limits_rad: (lo, hi),
                inertial: inertial(&link.name, &link.inertial)
                    .map_err(|m| invalid(&link_el(&link.name), m))?,
                visuals: visual_boxes(link),
            });
        }
        if tracks.len() != 4 || tracks.iter().filter(|t| t.side == Side::Left).count() != 2 {
            return Err(invalid(
                "<robot>",
                format!(
                    "needs four track links, two per side, found {}",
                    tracks.len()
                ),
            ));
        }
        let sidecar_path = sidecar_path(path, &text).map_err(|m| invalid("<uatv_tracks>", m))?;
        let sidecar = load_sidecar(&sidecar_path)?;
        Ok(Self {
            name: robot.name,
            path: path.to_path_buf(),
            hull: hull_inertial,
            hull_visuals: visual_boxes(hull),
            tracks,
            sidecar,
        })
    }
}

fn link_el(name: &str) -> String {
    format!("<link name=\"{name}\"><inertial>")
}

fn inertial(name: &str, i: &urdf_rs::Inertial) -> Result<Inertial, String> {
    let m = i.mass.value;
    // Written to reject NaN too: a NaN mass fails the range test.
    if !(0.0..1e6).contains(&m) || m == 0.0 {
        return Err(format!(
            "<mass> of '{name}' must be in (0, 1e6) kg, got {m} (a missing <inertial> reads as 0)"
        ));
    }
    let t = &i.inertia;
    if [t.ixy, t.ixz, t.iyz].iter().any(|p| p.abs() > 1e-12) {
        return Err("<inertia> products ixy, ixz, iyz must be 0 (principal axes)".into());
    }
    let d = [t.ixx, t.iyy, t.izz];
    if d.iter().any(|v| v.is_nan() || *v <= 0.0)
        || d[0] + d[1] < d[2]
        || d[1] + d[2] < d[0]
        || d[0] + d[2] < d[1]
    {
        return Err(format!(
            "<inertia> moments must be > 0 and obey the triangle inequality, got {d:?}"
        ));
    }
    if i.origin.rpy.iter().any(|r| r.abs() > 1e-12) {
        return Err("<origin> rpy must be 0 0 0".into());
    }
    Ok(Inertial {
        mass_kg: m,
        com_m: *i.origin.xyz,
        inertia_kg_m2: d,
    })
}

fn sidecar_path(urdf: &Path, text: &str) -> Result<PathBuf, String> {
    let start = text
        .find("<uatv_tracks ")
        .ok_or("missing element <uatv_tracks file=\"...\"/>")?;
    let rest = &text[start..text[start..].find('>').map_or(text.len(), |e| start + e)];
    let attr = rest
        .find("file=\"")
        .ok_or("missing attribute file=\"...\"")?
        + 6;
    let end = rest[attr..]
        .find('"')
        .ok_or("unterminated file attribute")?;
    let dir = urdf.parent().unwrap_or(Path::new("."));
    Ok(dir.join(&rest[attr..attr + end]))
}

/// Reads a vehicle file, naming it in the error.
fn read(path: &Path) -> Result<String, VehicleError> {
    std::fs::read_to_string(path).map_err(|source| VehicleError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn load_sidecar(path: &Path) -> Result<Sidecar, VehicleError> {
    let text = read(path)?;
    let invalid = |element: &str, message: String| VehicleError::Invalid {
        path: path.to_path_buf(),
        element: element.into(),
        message,
    };
    let sidecar: Sidecar = toml::from_str(&text).map_err(|e| invalid("toml", e.to_string()))?;
    sidecar
        .validate()
        .map_err(|e| invalid(e.field, e.to_string()))?;
    Ok(sidecar)
}

/// The directory of the shipped vehicles, `assets/vehicles`.
pub fn assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/vehicles")
}

/// A shipped vehicle by name (`pre`, `mid`, `post`) or a URDF path.
pub fn resolve(name_or_path: &str) -> Result<Vehicle, VehicleError> {
    let path = if crate::TrackDesign::by_name(name_or_path).is_some() {
        assets_dir().join(format!("{name_or_path}.urdf"))
    } else {
        PathBuf::from(name_or_path)
    };
    Vehicle::load(&path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_vehicles_weigh_40_kn_and_match_their_designs() {
        for name in ["pre", "mid", "post"] {
            let v = resolve(name).unwrap();
            assert!(
                (v.mass_kg() * terrain::GRAVITY - 40_000.0).abs() < 1e-3,
                "{name}"
            );
            for t in &v.tracks {
                assert!((t.inertial.mass_kg * terrain::GRAVITY - 3_922.66).abs() < 0.01);
            }
            let d = crate::TrackDesign::by_name(name).unwrap();
            let s = v.sidecar.track;
            assert_eq!(
                (s.width_mm, s.length_mm, s.grouser_height_mm),
                (d.width_mm, d.length_mm, d.grouser_height_mm)
            );
            assert_eq!(
                (s.grouser_spacing_mm, s.v_angle_deg),
                (d.grouser_spacing_mm, d.v_angle_deg)
            );
        }
    }

    #[test]
    fn tracks_are_labelled_fl_fr_rl_rr() {
        let v = resolve("post").unwrap();
        let labels: Vec<_> = v.tracks.iter().map(TrackModule::label).collect();
        assert_eq!(labels, ["fl", "fr", "rl", "rr"]);
    }
}
