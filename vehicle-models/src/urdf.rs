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
use crate::urdf_ranges;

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

    /// Height of the hull's belly above the belts' ground run, m: a track sunk deeper bellies
    /// the hull on the ground (the vehicle is immobilised). The hull's visuals are its shape;
    /// without any, the hull origin counts as the belly.
    pub fn belly_clearance_m(&self) -> f64 {
        let belly = self
            .hull_visuals
            .iter()
            .map(|v| v.origin_m[2] - 0.5 * v.size_m[2])
            .fold(0.0, f64::min);
        self.ground_depth_m() + belly
    }

    /// Loads and validates a URDF and the sidecar it names.
    pub fn load(path: &Path) -> Result<Self, VehicleError> {
        Self::from_urdf_str(&read(path)?, path)
    }

    /// Parses and validates URDF text read from `path`, which names it in errors and anchors
    /// the sidecar's file name; the sidecar is read from disk.
    pub fn from_urdf_str(text: &str, path: &Path) -> Result<Self, VehicleError> {
        Self::parse(text, path, &read)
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
                format!(
                    "needs exactly one root (hull) link, found {}: {} (a track link needs its \
                     pitch joint to the hull)",
                    roots.len(),
                    roots
                        .iter()
                        .map(|l| l.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        };
        let link_checks = |link: &urdf_rs::Link| {
            let el = link_el(&link.name);
            let inertial = urdf_ranges::inertial(&link.name, &link.inertial)
                .map_err(|m| invalid(&format!("{el}<inertial>"), m))?;
            let visuals = urdf_ranges::visual_boxes(link).map_err(|m| invalid(&el, m))?;
            Ok::<_, VehicleError>((inertial, visuals))
        };
        let (hull_inertial, hull_visuals) = link_checks(hull)?;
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
            urdf_ranges::pitch_axis(*joint.axis.xyz)
                .map_err(|m| invalid(&format!("{el}<axis>"), m))?;
            let origin = |m| invalid(&format!("{el}<origin>"), m);
            urdf_ranges::no_rotation(*joint.origin.rpy).map_err(origin)?;
            let pivot = urdf_ranges::position(*joint.origin.xyz).map_err(origin)?;
            let limits = urdf_ranges::pitch_limits(&joint.limit)
                .map_err(|m| invalid(&format!("{el}<limit>"), m))?;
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
            let (side_ok, sign, side) = match track.side() {
                Side::Left => (pivot[1] > 0.0, "> 0", "left"),
                Side::Right => (pivot[1] < 0.0, "< 0", "right"),
            };
            if !side_ok {
                return Err(origin(format!(
                    "y must be {sign} (track {track} runs on the {side}), got {}",
                    pivot[1]
                )));
            }
            if tracks[track].is_some() {
                return Err(invalid(
                    &format!("<link name=\"{}\">", link.name),
                    format!("track {track} is given twice"),
                ));
            }
            let (inertial, visuals) = link_checks(link)?;
            tracks[track] = Some(TrackModule {
                track,
                pivot_m: pivot,
                pitch_limits_rad: limits,
                inertial,
                visuals,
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
        let sidecar_text = read_sidecar(&sidecar_path).map_err(|e| {
            invalid(
                "<uatv_tracks>",
                format!("cannot read the sidecar it names: {e}"),
            )
        })?;
        let sidecar = Sidecar::from_toml_str(&sidecar_text, &sidecar_path)?;
        Ok(Self {
            name: robot.name,
            path: path.to_path_buf(),
            hull: hull_inertial,
            hull_visuals,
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
    format!("<link name=\"{name}\">")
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

    /// Loads the shipped post URDF with `from` replaced by `to` (once) and returns the error.
    fn post_error(from: &str, to: &str) -> String {
        let path = assets_dir().join("post.urdf");
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(from), "{from}");
        Vehicle::from_urdf_str(&text.replacen(from, to, 1), &path)
            .unwrap_err()
            .to_string()
    }

    /// NaN fails no `>` test, so each check must be one NaN fails (issue 16: a NaN joint
    /// origin was accepted and the run then diverged).
    #[test]
    fn nan_infinite_and_absurd_urdf_numbers_are_refused_by_element() {
        let pivot = r#"<origin xyz="0.8 0.85 -0.5" rpy="0 0 0"/>"#;
        let limit = r#"<limit lower="-0.35" upper="0.35" effort="1e5" velocity="10"/>"#;
        let inertia = r#"ixx="603.190447" ixy="0" ixz="0""#;
        for (from, to, expect) in [
            (
                pivot,
                r#"<origin xyz="0.8 NaN -0.5" rpy="0 0 0"/>"#,
                r#"<joint name="pitch_fl"><origin>: xyz = [0.8, NaN, -0.5]"#,
            ),
            (
                pivot,
                r#"<origin xyz="1e9 0.85 -0.5" rpy="0 0 0"/>"#,
                "within -100 ..= 100 m",
            ),
            (
                pivot,
                r#"<origin xyz="0.8 0.85 -0.5" rpy="0 NaN 0"/>"#,
                "rpy = [0.0, NaN, 0.0]: allowed 0 0 0 only",
            ),
            (
                r#"<axis xyz="0 1 0"/>"#,
                r#"<axis xyz="NaN 1 0"/>"#,
                "<axis>: must be 0 1 0",
            ),
            (
                limit,
                r#"<limit lower="-0.35" upper="0.35" effort="NaN" velocity="10"/>"#,
                "<limit>: effort = NaN",
            ),
            (
                limit,
                r#"<limit lower="-0.35" upper="NaN" effort="1e5" velocity="10"/>"#,
                "<limit>: need lower < 0 < upper",
            ),
            (
                inertia,
                r#"ixx="inf" ixy="0" ixz="0""#,
                r#"<link name="hull"><inertial>: <inertia> moments"#,
            ),
            (
                inertia,
                r#"ixx="603.190447" ixy="NaN" ixz="0""#,
                "products ixy, ixz, iyz must be 0",
            ),
            (
                r#"<mass value="2478.864852"/>"#,
                r#"<mass value="-1"/>"#,
                "<mass> of 'hull' must be in (0, 1000000) kg, got -1",
            ),
            (
                r#"<origin xyz="0 0 0" rpy="0 0 0"/><mass"#,
                r#"<origin xyz="0 inf 0" rpy="0 0 0"/><mass"#,
                "<inertial>: <origin> xyz = [0.0, inf, 0.0]",
            ),
            (
                r#"<box size="2.4 1.6 0.6"/>"#,
                r#"<box size="2.4 -1.6 0.6"/>"#,
                "<visual> 0: <geometry> extent [2.4, -1.6, 0.6]",
            ),
            (
                r#"<origin xyz="0 0 0.175" rpy="0 0 0"/>"#,
                r#"<origin xyz="0 0 0.175" rpy="0 0 1e300"/>"#,
                r#"<link name="track_fl">: <visual> 0: <origin> rpy"#,
            ),
        ] {
            let e = post_error(from, to);
            assert!(
                e.contains("post.urdf: ") && e.contains(expect),
                "{expect}: {e}"
            );
        }
    }

    #[test]
    fn sidecar_values_are_named_with_the_file() {
        let path = assets_dir().join("post.tracks.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        for (from, to, expect) in [
            (
                "belt_depth_m = 0.0",
                "belt_depth_m = nan",
                "belt_depth_m: track: field `belt_depth_m` = NaN",
            ),
            (
                "width_mm = 340.0",
                "width_mm = inf",
                "width_mm: track geometry: field `width_mm` = inf",
            ),
            (
                "efficiency = 0.9",
                "efficiency = 0.0",
                "`efficiency` = 0 is outside the allowed range 0.01 ..= 1",
            ),
            ("efficiency = 0.9", "efficiency = \"high\"", "invalid type"),
        ] {
            assert!(text.contains(from), "{from}");
            let e = Sidecar::from_toml_str(&text.replace(from, to), &path)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("post.tracks.toml: ") && e.contains(expect),
                "{expect}: {e}"
            );
        }
    }
}
