//! Loading a URDF four-track vehicle and its sidecar into a typed [`Vehicle`].
//!
//! The URDF holds the rigid bodies: a root hull link and four track-module links, each the
//! child of a revolute pitch joint about the lateral (y) axis. URDF has no place for track
//! data, and urdf-rs drops unknown elements, so the file names its sidecar in an element
//! `<uatv_tracks file="NAME.tracks.toml"/>` (urdfdom's `check_urdf` ignores unknown elements),
//! which is read here with a plain text scan.

use std::path::{Path, PathBuf};

use crate::sidecar::Sidecar;
pub use crate::track::Side;
use crate::track::{TRACKS, Track};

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

/// One track module: a rigid body pitching about a lateral pivot on the hull.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackModule {
    /// Which track it is (its link is named `track_` and the label, `track_fl`).
    pub track: Track,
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
    /// The name used in messages, recordings and plots (`fl`), [`Track::label`].
    pub fn label(&self) -> &'static str {
        self.track.label()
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
    /// The track modules, in vehicle order (index with a [`Track`]).
    pub tracks: [TrackModule; TRACKS],
    /// Track, grouser and drivetrain data.
    pub sidecar: Sidecar,
}

impl Vehicle {
    /// Total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.hull.mass_kg + self.tracks.iter().map(|t| t.inertial.mass_kg).sum::<f64>()
    }

    /// Depth of the belts' ground run below the hull origin, m: the front-left pivot's depth
    /// plus the belt's below its pivot (the shipped vehicles have all four pivots at one height).
    pub fn ground_depth_m(&self) -> f64 {
        -self.tracks[Track::Fl].pivot_m[2] + self.sidecar.track.belt_depth_m
    }

    /// Loads and validates a URDF and the sidecar it names.
    pub fn load(path: &Path) -> Result<Self, VehicleError> {
        Self::parse(&read(path)?, path, &read)
    }

    /// One of the shipped vehicles (`pre`, `mid`, `post`), built into the program so that it
    /// runs from any folder and when installed; `None` for another name.
    pub fn shipped(name: &str) -> Option<Result<Self, VehicleError>> {
        let (_, urdf, sidecar) = SHIPPED.iter().find(|(n, _, _)| *n == name)?;
        let origin = PathBuf::from(format!("<built-in>/{name}.urdf"));
        let embedded = |p: &Path| -> Result<String, VehicleError> {
            if p == Path::new(&format!("<built-in>/{name}.tracks.toml")) {
                Ok((*sidecar).to_string())
            } else {
                Err(VehicleError::Invalid {
                    path: p.to_path_buf(),
                    element: "<uatv_tracks>".into(),
                    message: "a built-in vehicle names its built-in sidecar".into(),
                })
            }
        };
        Some(Self::parse(urdf, &origin, &embedded))
    }

    /// Parses and validates URDF `text` read from `path` (which names it in errors and anchors
    /// the sidecar's path), reading the sidecar it names with `read_sidecar`.
    pub fn parse(
        text: &str,
        path: &Path,
        read_sidecar: &dyn Fn(&Path) -> Result<String, VehicleError>,
    ) -> Result<Self, VehicleError> {
        let invalid = |element: &str, message: String| VehicleError::Invalid {
            path: path.to_path_buf(),
            element: element.to_string(),
            message,
        };
        let robot =
            urdf_rs::read_from_string(text).map_err(|e| invalid("<robot>", e.to_string()))?;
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
        let mut tracks: [Option<TrackModule>; TRACKS] = Default::default();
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
            let track = link
                .name
                .strip_prefix("track_")
                .and_then(Track::from_label)
                .ok_or_else(|| {
                    invalid(
                        &format!("<link name=\"{}\">", link.name),
                        format!("a track link must be named {}", link_names(&Track::ALL)),
                    )
                })?;
            let pivot = *joint.origin.xyz;
            let (side_ok, sign, side) = match track.side() {
                Side::Left => (pivot[1] > 0.0, "> 0", "left"),
                Side::Right => (pivot[1] < 0.0, "< 0", "right"),
            };
            if !side_ok {
                return Err(invalid(
                    &format!("{el}<origin>"),
                    format!(
                        "y must be {sign} (track {track} runs on the {side}), got {}",
                        pivot[1]
                    ),
                ));
            }
            if tracks[track].is_some() {
                return Err(invalid(
                    &format!("<link name=\"{}\">", link.name),
                    format!("track {track} is given twice"),
                ));
            }
            tracks[track] = Some(TrackModule {
                track,
                pivot_m: pivot,
                pitch_limits_rad: (lo, hi),
                inertial: inertial(&link.name, &link.inertial)
                    .map_err(|m| invalid(&link_el(&link.name), m))?,
                visuals: visual_boxes(link),
            });
        }
        let missing: Vec<Track> = Track::ALL
            .into_iter()
            .filter(|&t| tracks[t].is_none())
            .collect();
        if !missing.is_empty() {
            return Err(invalid(
                "<robot>",
                format!(
                    "needs the four track links {}, missing {}",
                    link_names(&Track::ALL),
                    link_names(&missing)
                ),
            ));
        }
        let tracks = tracks.map(|t| t.expect("every track was checked present"));
        let sidecar_path = sidecar_path(path, text).map_err(|m| invalid("<uatv_tracks>", m))?;
        let sidecar = parse_sidecar(&sidecar_path, &read_sidecar(&sidecar_path)?)?;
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

/// Link names of `tracks`, `track_fl, track_fr`.
fn link_names(tracks: &[Track]) -> String {
    let names: Vec<String> = tracks.iter().map(|t| format!("track_{t}")).collect();
    names.join(", ")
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

fn parse_sidecar(path: &Path, text: &str) -> Result<Sidecar, VehicleError> {
    let invalid = |element: &str, message: String| VehicleError::Invalid {
        path: path.to_path_buf(),
        element: element.into(),
        message,
    };
    let sidecar: Sidecar = toml::from_str(text).map_err(|e| invalid("toml", e.to_string()))?;
    sidecar
        .validate()
        .map_err(|e| invalid(e.field, e.to_string()))?;
    Ok(sidecar)
}

/// The shipped vehicles (name, URDF, sidecar), embedded from `assets/vehicles`.
const SHIPPED: [(&str, &str, &str); 3] = [
    (
        "pre",
        include_str!("../../assets/vehicles/pre.urdf"),
        include_str!("../../assets/vehicles/pre.tracks.toml"),
    ),
    (
        "mid",
        include_str!("../../assets/vehicles/mid.urdf"),
        include_str!("../../assets/vehicles/mid.tracks.toml"),
    ),
    (
        "post",
        include_str!("../../assets/vehicles/post.urdf"),
        include_str!("../../assets/vehicles/post.tracks.toml"),
    ),
];

/// The checkout's `assets/vehicles` (for tests that copy and edit a shipped vehicle; the
/// program itself uses the built-in copies, [`Vehicle::shipped`]).
pub fn assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/vehicles")
}

/// A shipped vehicle by name (`pre`, `mid`, `post`, built in) or a URDF path.
pub fn resolve(name_or_path: &str) -> Result<Vehicle, VehicleError> {
    Vehicle::shipped(name_or_path).unwrap_or_else(|| Vehicle::load(Path::new(name_or_path)))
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
        assert_eq!(v.tracks.each_ref().map(|t| t.track), Track::ALL);
        assert_eq!(v.tracks[Track::Rl].pivot_m, [-0.8, 0.45, -0.5]);
        // Pivots 0.5 m below the hull origin, the belt's ground run at the pivot.
        assert_eq!(v.ground_depth_m(), 0.5);
    }

    /// The post vehicle with `edit` applied to its URDF text, loaded from a scratch folder.
    fn load_edited(case: &str, edit: impl Fn(String) -> String) -> Result<Vehicle, VehicleError> {
        let dir = std::env::temp_dir().join(format!("uatv-urdf-{}-{case}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let sidecar = "post.tracks.toml";
        std::fs::copy(assets_dir().join(sidecar), dir.join(sidecar)).unwrap();
        let text = std::fs::read_to_string(assets_dir().join("post.urdf")).unwrap();
        let path = dir.join("v.urdf");
        std::fs::write(&path, edit(text)).unwrap();
        let v = Vehicle::load(&path);
        std::fs::remove_dir_all(&dir).unwrap();
        v
    }

    #[test]
    fn tracks_load_in_vehicle_order_whatever_the_urdf_order() {
        // Swap the names of the front-left and rear-right links (and their joints' children),
        // with their pivots: the URDF then lists rr first.
        let v = load_edited("order", |t| {
            t.replace("track_fl", "track_tmp")
                .replace("track_rr", "track_fl")
                .replace("track_tmp", "track_rr")
                .replace("0.8 0.85 -0.5", "tmp")
                .replace("-0.8 -0.45 -0.5", "0.8 0.85 -0.5")
                .replace("tmp", "-0.8 -0.45 -0.5")
        })
        .unwrap();
        let post = resolve("post").unwrap();
        assert_eq!(v.tracks.each_ref().map(|t| t.track), Track::ALL);
        for t in Track::ALL {
            assert_eq!(v.tracks[t].pivot_m, post.tracks[t].pivot_m, "{t}");
        }
    }

    #[test]
    fn track_links_must_be_named_and_on_their_side() {
        let e = load_edited("name", |t| t.replace("track_rl", "track_x")).unwrap_err();
        let e = e.to_string();
        assert!(
            e.contains("<link name=\"track_x\">")
                && e.contains("track_fl, track_fr, track_rl, track_rr"),
            "{e}"
        );
        let e = load_edited("side", |t| t.replace("-0.8 0.45 -0.5", "-0.8 -0.45 -0.5"));
        let e = e.unwrap_err().to_string();
        assert!(
            e.contains("<origin>") && e.contains("y must be > 0 (track rl runs on the left)"),
            "{e}"
        );
    }
}
