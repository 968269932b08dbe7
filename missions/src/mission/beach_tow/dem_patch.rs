//! `[beach_tow.dem_patch]`: one track (or all four) on a DEM patch over a stretch of the beach
//! (`sim::soil::patch_stretch`), its validation against the beach, and the visits it reports.

use std::path::Path;

use serde::{Deserialize, Serialize};
use sim::Sim;
use sim::soil::lane::LEVEL_LANE_SLOPE_LIMIT_DEG;
use sim::soil::patch_stretch::{PatchStretch, PatchVisit, StretchSpec, VisitLog};
use terrain::beach::Beach;
use terrain::dem::rigs::patch::LaneSize;
use terrain::error::check_range;
use vehicle_models::Track;

use crate::error::Error;

/// The patched track(s): one track's label, or `"all"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum PatchedTracks {
    /// One track.
    One(Track),
    /// All four.
    All,
}

impl TryFrom<String> for PatchedTracks {
    type Error = String;

    fn try_from(s: String) -> Result<Self, String> {
        match s.as_str() {
            "all" => Ok(Self::All),
            _ => Track::from_label(&s)
                .map(Self::One)
                .ok_or_else(|| format!("`{s}`: allowed \"fl\", \"fr\", \"rl\", \"rr\" or \"all\"")),
        }
    }
}

impl From<PatchedTracks> for String {
    fn from(t: PatchedTracks) -> String {
        match t {
            PatchedTracks::One(t) => t.label().into(),
            PatchedTracks::All => "all".into(),
        }
    }
}

impl PatchedTracks {
    /// The tracks, in vehicle order.
    pub fn tracks(self) -> Vec<Track> {
        match self {
            Self::One(t) => vec![t],
            Self::All => Track::ALL.to_vec(),
        }
    }
}

/// `[beach_tow.dem_patch]`: which track(s) run on a DEM patch, at what particle size, where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeachPatchSection {
    /// The patched track: `"fl"`, `"fr"`, `"rl"`, `"rr"` or `"all"`.
    pub track: PatchedTracks,
    /// Particle radius over Table 1's 3 mm (coarse graining), 1–20.
    pub scale: f64,
    /// Seed of each patch's fill (its packing), any non-negative integer.
    #[serde(
        default = "sim::soil::dem_patch::default_seed",
        deserialize_with = "sim::soil::dem_patch::deserialize_seed"
    )]
    pub seed: u64,
    /// Sand depth of each patch's lane, m (8 particle diameters ..= 3 m; default 0.4 m, or 8
    /// diameters if more).
    #[serde(default)]
    pub depth_m: Option<f64>,
    /// Gap between each belt edge and its lane wall, m (2 particle diameters ..= 3 m;
    /// default 0.2 m, or 6 diameters if more).
    #[serde(default)]
    pub wall_gap_m: Option<f64>,
    /// Sand kept free ahead of the belt's front and behind its rear (its idlers' far points),
    /// m (2 particle diameters ..= 100 m; default 0.2 m, or 4 diameters if more); the sand
    /// beyond is held still.
    #[serde(default)]
    pub free_m: Option<f64>,
    /// A beach zone by name (`[[zones]] name` of the beach file): the stretch is the zone's x
    /// range (within `x_m` if both are given).
    #[serde(default)]
    pub zone: Option<String>,
    /// Cross-shore range (from, to) of the track's ground-run centre on the patch, m.
    #[serde(default)]
    pub x_m: Option<[f64; 2]>,
}

/// Sampling step of the slope check along the stretch, m.
const SLOPE_SAMPLE_M: f64 = 0.05;

impl BeachPatchSection {
    /// The stretch's x range on `beach` (the zone's range within `x_m`); errors name the
    /// mission file `path`, the field and what is allowed.
    pub fn stretch(&self, path: &Path, beach: &Beach) -> Result<[f64; 2], Error> {
        let o = "beach_tow.dem_patch";
        let input = |message: String| Error::Input {
            path: path.to_path_buf(),
            message,
        };
        let (x0, x1) = beach.x_range();
        let zone = match &self.zone {
            None => None,
            Some(name) => {
                let zones = &beach.spec().zones;
                let k = zones.iter().position(|z| &z.name == name).ok_or_else(|| {
                    let names: Vec<&str> = zones.iter().map(|z| z.name.as_str()).collect();
                    input(format!(
                        "{o}.zone = \"{name}\": no such zone on the beach; allowed {names:?}"
                    ))
                })?;
                let to = zones.get(k + 1).map_or(x1, |z| z.from_x_m);
                Some([zones[k].from_x_m.max(x0), to])
            }
        };
        if let Some([a, b]) = self.x_m
            && !(a < b && a >= x0 && b <= x1)
        {
            return Err(input(format!(
                "{o}.x_m = [{a}, {b}]: allowed {x0} <= from < to <= {x1} m"
            )));
        }
        let [a, b] = match (zone, self.x_m) {
            (Some(z), Some(x)) => [z[0].max(x[0]), z[1].min(x[1])],
            (Some(z), None) => z,
            (None, Some(x)) => x,
            (None, None) => {
                return Err(input(format!(
                    "{o}: needs `zone` (a beach zone's name) or `x_m` (from, to, m), or both"
                )));
            }
        };
        if a >= b {
            return Err(input(format!(
                "{o}: zone {:?} and x_m {:?} do not overlap: allowed an x_m range meeting the \
                 zone's",
                self.zone.as_deref().unwrap_or(""),
                self.x_m.unwrap_or_default()
            )));
        }
        // The patch is a level lane: its stretch must be no steeper than the lane allows.
        let samples = ((b - a) / SLOPE_SAMPLE_M).ceil() as usize;
        for k in 0..=samples {
            let x = a + (b - a) * k as f64 / samples.max(1) as f64;
            let slope = beach.slope(x).abs().to_degrees();
            if slope > LEVEL_LANE_SLOPE_LIMIT_DEG {
                return Err(input(format!(
                    "{o}: the stretch x {a} ..= {b} m reaches a {slope:.2}° slope at x = \
                     {x:.2} m; a patch is a level lane: allowed slopes <= \
                     {LEVEL_LANE_SLOPE_LIMIT_DEG}° (narrow it with x_m)"
                )));
            }
        }
        Ok([a, b])
    }

    /// Checks the fields on `beach`, naming them and their ranges.
    pub fn validate(&self, path: &Path, beach: &Beach) -> Result<(), Error> {
        check_range(
            "beach_tow.dem_patch",
            "scale",
            self.scale,
            1.0,
            20.0,
            "(× Table 1's 3 mm particle)",
        )
        .map_err(|e| Error::value(path, e))?;
        self.lane()
            .validate("beach_tow.dem_patch", self.scale)
            .map_err(|e| Error::value(path, e))?;
        self.stretch(path, beach).map(|_| ())
    }

    /// The lane size this section sets.
    fn lane(&self) -> LaneSize {
        LaneSize {
            depth_m: self.depth_m,
            wall_gap_m: self.wall_gap_m,
            free_m: self.free_m,
        }
    }

    /// Puts the patched tracks of `sim` on their patches over `stretch`, returning the logs
    /// to read their visits from after the run.
    pub fn install(
        &self,
        mut sim: Sim,
        stretch: [f64; 2],
        idler_radius_m: f64,
    ) -> (Sim, Vec<VisitLog>) {
        let mut logs = Vec::new();
        for track in self.track.tracks() {
            let spec = StretchSpec {
                track,
                x_m: stretch,
                scale: self.scale,
                seed: self.seed,
                lane: self.lane(),
                idler_radius_m,
            };
            let model = PatchStretch::new(Box::new(sim.station_soil(track)), spec);
            logs.push(model.log());
            sim = sim.with_soil_model(track, Box::new(model));
        }
        (sim, logs)
    }
}

/// Every visit of the logs' tracks to their patches, in track order.
pub fn visits(logs: &[VisitLog]) -> Vec<PatchVisit> {
    logs.iter().flat_map(VisitLog::visits).collect()
}
