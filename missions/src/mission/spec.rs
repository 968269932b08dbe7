//! Mission files (TOML): what to run, validated with errors naming file, field and range.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sim::{ContactParams, SimConfig};
use terrain::error::check_range;

use super::beach_tow::BeachTowSection;
use crate::error::Error;

/// Which mission a file describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// Dynamometer rig on flat soil: drawbar pull against imposed slip.
    DrawbarPull,
    /// Free climbs of increasing slopes: the steepest climbed at the operating slip.
    GradeClimb,
    /// From the water up a beach towing a pipeline.
    BeachTow,
}

/// Allowed rapier solver iterations per step.
pub const SOLVER_ITERATIONS: (usize, usize) = (1, 50);
/// Allowed contact stations per track.
pub const STATIONS: (usize, usize) = (2, 400);

/// Numerical settings of the simulation, `[sim]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSection {
    /// Fixed step, s.
    pub dt_s: f64,
    /// Rapier solver iterations per step.
    #[serde(
        deserialize_with = "crate::whole::whole::<_, { SOLVER_ITERATIONS.0 }, { SOLVER_ITERATIONS.1 }>"
    )]
    pub solver_iterations: usize,
    /// Contact stations per track.
    #[serde(deserialize_with = "crate::whole::whole::<_, { STATIONS.0 }, { STATIONS.1 }>")]
    pub stations: usize,
    /// Passive-thrust mobilisation displacement / grouser height (Clough & Duncan 1991).
    pub passive_mobilisation_ratio: f64,
}

impl Default for SimSection {
    fn default() -> Self {
        let c = SimConfig::default();
        Self {
            dt_s: c.dt_s,
            solver_iterations: c.solver_iterations,
            stations: c.stations,
            passive_mobilisation_ratio: c.contact.passive_mobilisation_ratio,
        }
    }
}

impl SimSection {
    /// The simulation configuration.
    pub fn config(&self) -> SimConfig {
        SimConfig {
            dt_s: self.dt_s,
            solver_iterations: self.solver_iterations,
            stations: self.stations,
            contact: ContactParams {
                passive_mobilisation_ratio: self.passive_mobilisation_ratio,
                ..ContactParams::default()
            },
            ..SimConfig::default()
        }
    }
}

/// `[drawbar_pull]`: the dynamometer rig.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrawbarPullSection {
    /// Belt speed the motors hold, m/s.
    pub belt_speed_m_s: f64,
    /// Slip at which `drawbar_pull_n` is reported.
    pub operating_slip: f64,
    /// Slips of the DP–slip sweep (the operating slip is added if missing).
    pub slips: Vec<f64>,
    /// Time to reach steady state at each slip, s.
    pub settle_s: f64,
    /// Averaging window after settling, s.
    pub measure_s: f64,
    /// One track on a moving DEM sand patch instead of the analytic model
    /// (`[drawbar_pull.dem_patch]`, `sim::soil::dem_patch`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dem_patch: Option<sim::soil::dem_patch::DemPatchOptions>,
}

/// `[grade_climb]`: ramps of increasing slope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradeClimbSection {
    /// Belt speed the motors hold, m/s.
    pub belt_speed_m_s: f64,
    /// Largest steady slip that still counts as climbing.
    pub operating_slip: f64,
    /// Ramp slopes tried in increasing order, degrees.
    pub slopes_deg: Vec<f64>,
    /// Bisection stops when the bracket is narrower than this, degrees.
    pub tolerance_deg: f64,
    /// Time to reach steady speed on each ramp, s.
    pub settle_s: f64,
    /// Averaging window after settling, s.
    pub measure_s: f64,
}

/// What a mission file runs: its `kind` with that kind's section.
#[derive(Debug, Clone, PartialEq)]
pub enum Mission {
    /// `kind = "drawbar-pull"` with `[drawbar_pull]`.
    DrawbarPull(DrawbarPullSection),
    /// `kind = "grade-climb"` with `[grade_climb]`.
    GradeClimb(GradeClimbSection),
    /// `kind = "beach-tow"` with `[beach_tow]`.
    BeachTow(Box<BeachTowSection>),
}

impl Mission {
    /// Which mission this is.
    pub fn kind(&self) -> Kind {
        match self {
            Mission::DrawbarPull(_) => Kind::DrawbarPull,
            Mission::GradeClimb(_) => Kind::GradeClimb,
            Mission::BeachTow(_) => Kind::BeachTow,
        }
    }
}

/// A whole mission file, as written: the sections of every kind optional (see [`MissionFile`]).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileText {
    name: String,
    kind: Kind,
    vehicle: String,
    #[serde(default)]
    soil: Option<String>,
    #[serde(default)]
    sim: SimSection,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    drawbar_pull: Option<DrawbarPullSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    grade_climb: Option<GradeClimbSection>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    beach_tow: Option<BeachTowSection>,
}

impl From<MissionFile> for FileText {
    fn from(m: MissionFile) -> Self {
        let kind = m.kind();
        let (mut drawbar_pull, mut grade_climb, mut beach_tow) = (None, None, None);
        match m.mission {
            Mission::DrawbarPull(d) => drawbar_pull = Some(d),
            Mission::GradeClimb(g) => grade_climb = Some(g),
            Mission::BeachTow(b) => beach_tow = Some(*b),
        }
        Self {
            name: m.name,
            kind,
            vehicle: m.vehicle,
            soil: m.soil,
            sim: m.sim,
            drawbar_pull,
            grade_climb,
            beach_tow,
        }
    }
}

/// A whole mission file, read and validated; it serializes as it is written.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(into = "FileText")]
pub struct MissionFile {
    /// Mission name, used in reports.
    pub name: String,
    /// Default vehicle (`pre`, `mid`, `post` or a URDF path); `--vehicle` overrides it.
    pub vehicle: String,
    /// Soil preset or TOML path; default: the calibrated soil.
    pub soil: Option<String>,
    /// Numerical settings, `[sim]`.
    pub sim: SimSection,
    /// The mission and its section.
    pub mission: Mission,
    /// Where the file was read from (names it in errors and anchors relative paths in it).
    pub path: PathBuf,
}

impl MissionFile {
    /// Reads, parses and validates a mission file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::parse(&text, path)
    }

    /// Parses and validates mission text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &Path) -> Result<Self, Error> {
        let bad = |message: String| Error::Input {
            path: origin.to_path_buf(),
            message,
        };
        let file: FileText = toml::from_str(text).map_err(|source| Error::Parse {
            path: origin.to_path_buf(),
            source,
        })?;
        let kind = kind_name(file.kind);
        let own = kind.replace('-', "_");
        let sections = [
            ("drawbar_pull", file.drawbar_pull.is_some()),
            ("grade_climb", file.grade_climb.is_some()),
            ("beach_tow", file.beach_tow.is_some()),
        ];
        let missing = || bad(format!("kind = \"{kind}\" needs a [{own}] section"));
        let mission = match file.kind {
            Kind::DrawbarPull => Mission::DrawbarPull(file.drawbar_pull.ok_or_else(missing)?),
            Kind::GradeClimb => Mission::GradeClimb(file.grade_climb.ok_or_else(missing)?),
            Kind::BeachTow => Mission::BeachTow(Box::new(file.beach_tow.ok_or_else(missing)?)),
        };
        if let Some((other, _)) = sections.iter().find(|(s, present)| *present && *s != own) {
            return Err(bad(format!(
                "section [{other}] does not belong to kind = \"{kind}\": allowed only [{own}]"
            )));
        }
        let mut file = MissionFile {
            name: file.name,
            vehicle: file.vehicle,
            soil: file.soil,
            sim: file.sim,
            mission,
            path: origin.to_path_buf(),
        };
        file.anchor_paths();
        file.validate(origin)?;
        Ok(file)
    }

    /// Which mission the file describes.
    pub fn kind(&self) -> Kind {
        self.mission.kind()
    }

    /// The `[drawbar_pull]` section, or an error naming the file when it is another kind.
    pub fn drawbar_pull(&self) -> Result<&DrawbarPullSection, Error> {
        match &self.mission {
            Mission::DrawbarPull(d) => Ok(d),
            _ => Err(self.not_kind(Kind::DrawbarPull)),
        }
    }

    /// The `[grade_climb]` section, or an error naming the file when it is another kind.
    pub fn grade_climb(&self) -> Result<&GradeClimbSection, Error> {
        match &self.mission {
            Mission::GradeClimb(g) => Ok(g),
            _ => Err(self.not_kind(Kind::GradeClimb)),
        }
    }

    /// The `[beach_tow]` section, or an error naming the file when it is another kind.
    pub fn beach_tow(&self) -> Result<&BeachTowSection, Error> {
        match &self.mission {
            Mission::BeachTow(b) => Ok(b),
            _ => Err(self.not_kind(Kind::BeachTow)),
        }
    }

    fn not_kind(&self, wanted: Kind) -> Error {
        Error::Input {
            path: self.path.clone(),
            message: format!(
                "field `kind` = \"{}\": this needs a {} mission",
                kind_name(self.kind()),
                kind_name(wanted)
            ),
        }
    }

    /// One rule for every file a mission names (`vehicle`, `soil`, `beach_tow.beach`): a
    /// relative path is relative to the mission file's folder, not to the working directory;
    /// preset names (`post`, `dry-sand`) stay names.
    fn anchor_paths(&mut self) {
        let Some(dir) = self.path.parent() else {
            return;
        };
        let anchor = |p: &str| -> String {
            let path = Path::new(p);
            if path.is_relative() {
                dir.join(path).to_string_lossy().into_owned()
            } else {
                p.to_string()
            }
        };
        if vehicle_models::TrackDesign::by_name(&self.vehicle).is_none() {
            self.vehicle = anchor(&self.vehicle);
        }
        if let Some(s) = &self.soil
            && !terrain::soil::PRESET_NAMES.contains(&s.as_str())
        {
            self.soil = Some(anchor(s));
        }
        if let Mission::BeachTow(t) = &mut self.mission
            && let Some(b) = t.beach.as_mut()
            && b.is_relative()
        {
            *b = dir.join(&*b);
        }
    }

    /// The mission with an explicit `--soil` flag in place of its `soil` (a flag always
    /// overrides the file; the flag's path is the user's, relative to the working directory).
    pub fn with_soil_flag(mut self, flag: Option<&str>) -> Result<Self, Error> {
        if let Some(f) = flag {
            terrain::Soil::resolve(f).map_err(|e| Error::flag(format!("--soil {f}"), e))?;
            self.soil = Some(f.to_string());
        }
        Ok(self)
    }

    /// The mission's soil, when it names one (`soil = …`), read and checked, the error naming
    /// the mission file and the field.
    pub fn soil(&self) -> Result<Option<terrain::Soil>, Error> {
        self.soil
            .as_deref()
            .map(|s| {
                terrain::Soil::resolve(s).map_err(|e| {
                    let allowed = terrain::soil::PRESET_NAMES.join(", ");
                    Error::field(
                        &self.path,
                        format!(
                            "field `soil` = {s:?} (allowed a soil preset ({allowed}) or a soil \
                             TOML file, relative to the mission file)"
                        ),
                        e,
                    )
                })
            })
            .transpose()
    }

    fn validate(&self, path: &Path) -> Result<(), Error> {
        crate::output::check_name("name", &self.name).map_err(|message| Error::Input {
            path: path.to_path_buf(),
            message,
        })?;
        let w = |e| Error::value(path, e);
        let s = &self.sim;
        check_range("sim", "dt_s", s.dt_s, 1e-4, 0.01, "s").map_err(w)?;
        check_range(
            "sim",
            "solver_iterations",
            s.solver_iterations as f64,
            SOLVER_ITERATIONS.0 as f64,
            SOLVER_ITERATIONS.1 as f64,
            "",
        )
        .map_err(w)?;
        let (lo, hi) = STATIONS;
        check_range(
            "sim",
            "stations",
            s.stations as f64,
            lo as f64,
            hi as f64,
            "",
        )
        .map_err(w)?;
        check_range(
            "sim",
            "passive_mobilisation_ratio",
            s.passive_mobilisation_ratio,
            1e-3,
            0.1,
            "",
        )
        .map_err(w)?;
        let times = |o: &str, settle: f64, measure: f64| -> Result<(), Error> {
            check_range(o, "settle_s", settle, 0.1, 600.0, "s").map_err(w)?;
            check_range(o, "measure_s", measure, 0.01, 600.0, "s").map_err(w)?;
            Ok(())
        };
        match &self.mission {
            Mission::DrawbarPull(d) => {
                let o = "drawbar_pull";
                check_range(o, "belt_speed_m_s", d.belt_speed_m_s, 0.05, 5.0, "m/s").map_err(w)?;
                check_range(o, "operating_slip", d.operating_slip, 0.01, 0.9, "").map_err(w)?;
                for &i in &d.slips {
                    check_range(o, "slips", i, 0.0, 0.9, "(each)").map_err(w)?;
                }
                times(o, d.settle_s, d.measure_s)?;
                if let Some(p) = &d.dem_patch {
                    // `track` is checked when read (a `Track`: fl, fr, rl, rr); the scale
                    // against the coarse-graining range of `terrain::dem::CoarseGraining::table1`.
                    check_range(
                        "drawbar_pull.dem_patch",
                        "scale",
                        p.scale,
                        1.0,
                        20.0,
                        "(× Table 1's 3 mm particle)",
                    )
                    .map_err(w)?;
                    p.lane()
                        .validate("drawbar_pull.dem_patch", p.scale)
                        .map_err(w)?;
                }
            }
            Mission::GradeClimb(g) => {
                let o = "grade_climb";
                check_range(o, "belt_speed_m_s", g.belt_speed_m_s, 0.05, 5.0, "m/s").map_err(w)?;
                check_range(o, "operating_slip", g.operating_slip, 0.01, 0.9, "").map_err(w)?;
                check_range(o, "tolerance_deg", g.tolerance_deg, 1e-3, 5.0, "deg").map_err(w)?;
                check_range(
                    o,
                    "slopes_deg (count)",
                    g.slopes_deg.len() as f64,
                    2.0,
                    100.0,
                    "",
                )
                .map_err(w)?;
                for pair in g.slopes_deg.windows(2) {
                    if pair[1] <= pair[0] {
                        return Err(Error::Input {
                            path: path.to_path_buf(),
                            message: format!(
                                "grade_climb: slopes_deg must increase, got {} then {}",
                                pair[0], pair[1]
                            ),
                        });
                    }
                }
                for &a in &g.slopes_deg {
                    check_range(o, "slopes_deg", a, 0.0, 60.0, "deg (each)").map_err(w)?;
                }
                times(o, g.settle_s, g.measure_s)?;
            }
            Mission::BeachTow(b) => b.validate(path)?,
        }
        self.soil()?;
        Ok(())
    }
}

/// The file spelling of a kind.
pub fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::DrawbarPull => "drawbar-pull",
        Kind::GradeClimb => "grade-climb",
        Kind::BeachTow => "beach-tow",
    }
}

/// The default job's mission, `assets/missions/beach-tow.toml` (built in).
pub fn default_beach_tow() -> Result<MissionFile, Error> {
    MissionFile::parse(
        include_str!("../../../assets/missions/beach-tow.toml"),
        Path::new("<built-in assets/missions/beach-tow.toml>"),
    )
}

/// The shipped mission files, `assets/missions`.
pub fn assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/missions")
}
