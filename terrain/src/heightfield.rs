//! Deformable soil bed: a regular grid remembering plastic sinkage per cell, with soil zones.
//!
//! Loading follows Bekker (paper eq 1, Wong eq 2.1); unloading and reloading follow Wong's
//! linear repetitive-loading model (Wong §2.4.3, eq 2.47): below the largest sinkage z_u a cell
//! has already reached, the pressure is p = p_u − k_u·(z_u − z), with p_u = k·z_uⁿ, so a second
//! pass over a rut first recovers the elastic rebound and then continues on the virgin curve.
//!
//! A pass is one loading cycle (as in Wong's multi-pass treatment): while a cell is under a
//! track it loads along the curve from the state it had when the track arrived, and the
//! sinkage it reaches is committed as its new plastic state when no contact touched it in a
//! whole step ([`Heightfield::end_step`]). Without this the stations of one rigid track would
//! ratchet each other's cells deeper within a single pass.
//!
//! Assumption: the unloading stiffness k_u is a single value per zone (Wong's k_u = k₀ + A_u·z_u
//! with A_u = 0); no measured k_u for the calibrated beach sand exists, so the default
//! [`DEFAULT_UNLOADING_RATIO`] is a stated assumption, not a fit.
//!
//! Near-rigid soils: Bekker's p = k·zⁿ with n < 1 has an unbounded tangent n·k·z^(n−1) at
//! z → 0, which no explicit contact step can follow once a track vibrates by more than its
//! sinkage (Wong's heavy and lean clays, n = 0.11–0.15, sink micrometres under a track). A bed
//! may bound the tangent with a linear toe ([`Heightfield::set_toe_stiffness`]): below the
//! sinkage z_e where the secant k·z_e^(n−1) equals the bound k_t, p = k_t·z, which meets the
//! Bekker curve at z_e (continuous, and steeper than it nowhere above). Only sinkages below
//! z_e change; the simulation sets k_t from its step, the track's mass and the f32 resolution
//! of its poses at the bed's height (`sim::soil::station::contact_stiffness_bound`).
//!
//! Zone edges: by default a zone's soil starts sharply at its edge. A bed may instead grade the
//! pressure–sinkage law across every x edge over a band of width w ([`Heightfield::with_transition`]):
//! within |x − x_edge| < w/2 the Bekker modulus k = kc/b + kφ is interpolated geometrically
//! and the exponent n linearly, ln k = (1 − s)·ln k_A + s·ln k_B, n = (1 − s)·n_A + s·n_B with
//! s = (x − x_edge + w/2)/w. This is a modelling assumption (no source measures the grading): a
//! real beach grades from saturated to dry sand as the moisture content falls over metres,
//! and a sharp edge between a sand sinking 0.5 mm and one sinking 30 mm under the same track
//! makes a station's contact stiffness jump 30-fold within one step. The log-linear blend
//! makes ln z (the sinkage at a given pressure) vary smoothly across the band, where a linear
//! blend of pressures would leave the stiff soil in charge until the far end of the band.
//! Shear strength, grouser thrust and the motion resistances keep the soil of the zone the
//! point is in ([`Heightfield::soil_at`]): they carry no contact stiffness.

use crate::bekker;
use crate::soil::Soil;

/// Default unloading stiffness as a multiple of the secant stiffness p_u/z_u (dimensionless):
/// 5 means the elastic rebound is 20 % of the sinkage reached (assumed; Wong Fig. 2.27 shows
/// unloading lines several times steeper than the loading curve for sand).
pub const DEFAULT_UNLOADING_RATIO: f64 = 5.0;

/// A rectangular zone of the bed with its own soil.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Lower corner (x, y), m.
    pub min: [f64; 2],
    /// Upper corner (x, y), m.
    pub max: [f64; 2],
    /// The zone's soil.
    pub soil: Soil,
}

/// Soil state of one grid cell.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Cell {
    /// Largest sinkage below the original surface reached in completed passes, z_u, m.
    max_sinkage_m: f64,
    /// Largest sinkage in the pass under way, m.
    pending_m: f64,
    /// Step in which a contact last pressed this cell.
    touched: u64,
}

/// Pressure and state change of one contact patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Normal pressure, Pa.
    pub pressure_pa: f64,
    /// True when the patch is on the virgin (loading) branch: it is compacting unbroken soil.
    pub virgin: bool,
    /// Tangent stiffness dp/dz of the branch it is on, Pa/m.
    pub stiffness_pa_m: f64,
}

/// A flat deformable bed of square cells with soil zones; outside every zone the base soil applies.
#[derive(Debug, Clone)]
pub struct Heightfield {
    origin: [f64; 2],
    cell_m: [f64; 2],
    nx: usize,
    ny: usize,
    surface_z_m: f64,
    /// Undisturbed surface heights at the (nx + 1)·(ny + 1) cell corners, m; empty for a level bed.
    nodes: Vec<f64>,
    cells: Vec<Cell>,
    base: Soil,
    zones: Vec<Zone>,
    unloading_ratio: f64,
    step: u64,
    in_pass: Vec<usize>,
    /// Count of steps that deepened some cell's plastic sinkage (recorders redraw on change).
    revision: u64,
    /// Width of the band graded across each zone's x edges, m (0: sharp edges).
    transition_m: f64,
    /// Bound on the loading branch's tangent stiffness (the linear toe), Pa/m.
    toe_stiffness_pa_m: f64,
}

/// Layout of a bed's cell grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Lower corner (x, y), m.
    pub origin_m: [f64; 2],
    /// Cell size (along x, along y), m.
    pub cell_m: [f64; 2],
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
}

impl Heightfield {
    /// A bed from `origin` (x, y), m, of `nx × ny` cells of size `cell_m` (along x, along y), m, with its undisturbed
    /// surface at height `surface_z_m`, m, on soil `base`.
    pub fn new(
        origin: [f64; 2],
        cell_m: [f64; 2],
        nx: usize,
        ny: usize,
        surface_z_m: f64,
        base: Soil,
    ) -> Self {
        Self {
            origin,
            cell_m,
            nx,
            ny,
            surface_z_m,
            nodes: Vec::new(),
            cells: vec![Cell::default(); nx * ny],
            base,
            zones: Vec::new(),
            unloading_ratio: DEFAULT_UNLOADING_RATIO,
            step: 1,
            in_pass: Vec::new(),
            revision: 0,
            transition_m: 0.0,
            toe_stiffness_pa_m: f64::INFINITY,
        }
    }

    /// Grades the pressure–sinkage law across each zone's x edges over a band `width_m` wide,
    /// m (see the module notes; 0 keeps sharp edges). Zones should be wider than the band.
    pub fn with_transition(mut self, width_m: f64) -> Self {
        self.transition_m = width_m.max(0.0);
        self
    }

    /// Width of the graded band at zone edges, m.
    pub fn transition(&self) -> f64 {
        self.transition_m
    }

    /// Adds a soil zone; later zones take precedence where zones overlap.
    pub fn with_zone(mut self, zone: Zone) -> Self {
        self.zones.push(zone);
        self
    }

    /// Largest magnitude of the undisturbed surface height anywhere on the bed, m.
    pub fn max_abs_height_m(&self) -> f64 {
        // A shaped bed's surface is its nodes alone (`surface_z_m` is then unused).
        if self.nodes.is_empty() {
            return self.surface_z_m.abs();
        }
        self.nodes.iter().fold(0.0, |m, z| m.max(z.abs()))
    }

    /// Bounds the virgin curve's tangent stiffness by `stiffness_pa_m`, Pa/m, with a linear toe
    /// at small sinkage (module notes); infinite (the default) keeps Bekker's curve throughout.
    pub fn set_toe_stiffness(&mut self, stiffness_pa_m: f64) {
        self.toe_stiffness_pa_m = stiffness_pa_m;
    }

    /// Pressure of the virgin curve k·zⁿ (with the linear toe) at sinkage `z`, Pa, and its
    /// tangent dp/dz, Pa/m.
    fn virgin(&self, k: f64, n: f64, z: f64) -> (f64, f64) {
        if z <= 0.0 {
            return (0.0, 0.0);
        }
        let p = k * z.powf(n);
        // Below z_e the secant p/z exceeds the bound (for n < 1 it falls with z).
        let kt = self.toe_stiffness_pa_m;
        if n < 1.0 && p > kt * z {
            return (kt * z, kt);
        }
        (p, n * p / z)
    }

    /// Sets the unloading stiffness ratio k_u/(p_u/z_u) (dimensionless, > 1).
    pub fn with_unloading_ratio(mut self, ratio: f64) -> Self {
        self.unloading_ratio = ratio.max(1.0);
        self
    }

    /// Shapes the undisturbed surface as `height(x, y)`, m, sampled at the cell corners and
    /// interpolated bilinearly between them (a beach profile, a ramp).
    pub fn with_surface(mut self, height: impl Fn(f64, f64) -> f64) -> Self {
        let (ox, oy) = (self.origin[0], self.origin[1]);
        self.nodes = (0..=self.ny)
            .flat_map(|j| (0..=self.nx).map(move |i| (i, j)))
            .map(|(i, j)| {
                height(
                    ox + i as f64 * self.cell_m[0],
                    oy + j as f64 * self.cell_m[1],
                )
            })
            .collect();
        self
    }

    /// A bed over `beach`: cells of `cell_m` from the beach's first to last profile x and across
    /// its width, surface from the profile (with undulation), one zone per beach zone, graded
    /// across the zone edges over the beach's `transition_m`.
    pub fn from_beach(beach: &crate::beach::Beach, cell_m: f64) -> Self {
        let (x0, x1) = beach.x_range();
        let w = beach.spec().width_m;
        let nx = ((x1 - x0) / cell_m).ceil().max(1.0) as usize;
        let ny = (w / cell_m).ceil().max(1.0) as usize;
        let zones = &beach.spec().zones;
        let mut bed = Self::new(
            [x0, -0.5 * w],
            [cell_m, cell_m],
            nx,
            ny,
            beach.water_level(),
            beach.soils()[0].clone(),
        )
        .with_surface(|x, y| beach.height(x, y))
        .with_transition(beach.spec().transition_m);
        for (k, z) in zones.iter().enumerate() {
            let end = zones.get(k + 1).map_or(f64::INFINITY, |n| n.from_x_m);
            bed = bed.with_zone(Zone {
                min: [z.from_x_m, f64::NEG_INFINITY],
                max: [end, f64::INFINITY],
                soil: beach.soils()[k].clone(),
            });
        }
        bed
    }

    /// The cell grid's layout.
    pub fn grid(&self) -> Grid {
        Grid {
            origin_m: self.origin,
            cell_m: self.cell_m,
            nx: self.nx,
            ny: self.ny,
        }
    }

    /// Index of the zone whose soil applies at (x, y), m, in the order added; `None` on the base soil.
    pub fn zone_index(&self, x: f64, y: f64) -> Option<usize> {
        self.zones
            .iter()
            .rposition(|z| x >= z.min[0] && x < z.max[0] && y >= z.min[1] && y < z.max[1])
    }

    /// Changes when a pass deepens the bed anywhere (a count of such steps).
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Height of the undisturbed level surface, m (the bed's reference height when shaped).
    pub fn original_surface(&self) -> f64 {
        self.surface_z_m
    }

    /// Bilinear cell coordinates of (x, y): corner index (i, j) and fractions (fx, fy), clamped to the grid.
    fn cell_coords(&self, x: f64, y: f64) -> (usize, usize, f64, f64) {
        let u = ((x - self.origin[0]) / self.cell_m[0]).clamp(0.0, self.nx as f64);
        let v = ((y - self.origin[1]) / self.cell_m[1]).clamp(0.0, self.ny as f64);
        let (i, j) = (
            (u.floor() as usize).min(self.nx - 1),
            (v.floor() as usize).min(self.ny - 1),
        );
        (i, j, u - i as f64, v - j as f64)
    }

    /// Undisturbed surface height at (x, y), m, and its gradient (∂z/∂x, ∂z/∂y).
    pub fn surface(&self, x: f64, y: f64) -> (f64, [f64; 2]) {
        if self.nodes.is_empty() {
            return (self.surface_z_m, [0.0, 0.0]);
        }
        let (i, j, fx, fy) = self.cell_coords(x, y);
        let w = self.nx + 1;
        let h = |a: usize, b: usize| self.nodes[(j + b) * w + i + a];
        let (h00, h10, h01, h11) = (h(0, 0), h(1, 0), h(0, 1), h(1, 1));
        let z = h00 * (1.0 - fx) * (1.0 - fy)
            + h10 * fx * (1.0 - fy)
            + h01 * (1.0 - fx) * fy
            + h11 * fx * fy;
        let dzdx = ((h10 - h00) * (1.0 - fy) + (h11 - h01) * fy) / self.cell_m[0];
        let dzdy = ((h01 - h00) * (1.0 - fx) + (h11 - h10) * fx) / self.cell_m[1];
        (z, [dzdx, dzdy])
    }

    /// The soil at (x, y), m.
    pub fn soil_at(&self, x: f64, y: f64) -> &Soil {
        self.zone_index(x, y)
            .map_or(&self.base, |k| &self.zones[k].soil)
    }

    /// Bekker's modulus k = kc/b + kφ (N/m^(n+2)) and exponent n at (x, y) under a plate of
    /// width `width_m`, m: the soil's own, or graded across a zone edge (module notes).
    pub fn bekker_law(&self, x: f64, y: f64, width_m: f64) -> (f64, f64) {
        let own = |soil: &Soil| (bekker::stiffness(soil, width_m), soil.n());
        let h = 0.5 * self.transition_m;
        if h <= 0.0 {
            return own(self.soil_at(x, y));
        }
        let (a, b) = (self.zone_index(x - h, y), self.zone_index(x + h, y));
        if a == b {
            return own(self.soil_at(x, y));
        }
        // The edge between the two: where zone b starts, or else where zone a ends.
        let edge = b
            .map(|k| self.zones[k].min[0])
            .filter(|&e| e > x - h && e <= x + h)
            .or_else(|| a.map(|k| self.zones[k].max[0]))
            .unwrap_or(x);
        let s = ((x + h - edge) / (2.0 * h)).clamp(0.0, 1.0);
        let soil = |k: Option<usize>| k.map_or(&self.base, |k| &self.zones[k].soil);
        let ((ka, na), (kb, nb)) = (own(soil(a)), own(soil(b)));
        (
            ((1.0 - s) * ka.ln() + s * kb.ln()).exp(),
            (1.0 - s) * na + s * nb,
        )
    }

    fn index(&self, x: f64, y: f64) -> Option<usize> {
        let u = (x - self.origin[0]) / self.cell_m[0];
        let v = (y - self.origin[1]) / self.cell_m[1];
        let inside = u >= 0.0 && v >= 0.0 && u < self.nx as f64 && v < self.ny as f64;
        // Truncation is the floor for u, v ≥ 0 (and, unlike `floor`, no libm call).
        inside.then(|| v as usize * self.nx + u as usize)
    }

    /// Largest sinkage reached at (x, y) so far, m (0 outside the grid or on untouched soil).
    pub fn max_sinkage(&self, x: f64, y: f64) -> f64 {
        self.index(x, y)
            .map_or(0.0, |k| self.cells[k].max_sinkage_m)
    }

    /// Height of the rut floor at (x, y) after unloading (plastic sinkage minus elastic rebound), m.
    pub fn rut_surface(&self, x: f64, y: f64) -> f64 {
        self.surface(x, y).0 - self.max_sinkage(x, y) * (1.0 - 1.0 / self.unloading_ratio)
    }

    /// Pressure under a plate of width `width_m` whose bottom is at sinkage `sinkage_m` (measured
    /// along the surface normal) below the original surface at (x, y), without changing the bed, Pa.
    pub fn pressure(&self, x: f64, y: f64, width_m: f64, sinkage_m: f64) -> Contact {
        let (k, n) = self.bekker_law(x, y, width_m);
        let zu = self.max_sinkage(x, y);
        if sinkage_m >= zu {
            let (p, stiffness) = self.virgin(k, n, sinkage_m);
            return Contact {
                pressure_pa: p,
                virgin: sinkage_m > zu,
                stiffness_pa_m: stiffness,
            };
        }
        let pu = self.virgin(k, n, zu).0;
        let ku = self.unloading_ratio * pu / zu;
        let p = pu - ku * (zu - sinkage_m);
        Contact {
            pressure_pa: p.max(0.0),
            virgin: false,
            stiffness_pa_m: if p > 0.0 { ku } else { 0.0 },
        }
    }

    /// Records that a plate of width `width_m` centred at (x, y) reached `sinkage_m` in the pass
    /// under way: every cell across the plate keeps the largest such sinkage until the pass ends.
    pub fn press(&mut self, x: f64, y: f64, width_m: f64, sinkage_m: f64) {
        let u = (x - self.origin[0]) / self.cell_m[0];
        if !(u >= 0.0 && u < self.nx as f64) {
            return;
        }
        let i = u as usize;
        // Rows whose centres lie under the plate (at least the one under its centre line).
        let row = |yy: f64| (yy - self.origin[1]) / self.cell_m[1] - 0.5;
        let half = 0.5 * width_m;
        let centre = round_i(row(y));
        let lo = ceil_i(row(y - half)).min(centre).max(0);
        let hi = floor_i(row(y + half)).max(centre).min(self.ny as i64 - 1);
        for j in lo..=hi {
            let k = j as usize * self.nx + i;
            let c = &mut self.cells[k];
            if c.touched == 0 {
                self.in_pass.push(k);
            }
            c.pending_m = c.pending_m.max(sinkage_m);
            c.touched = self.step;
        }
    }

    /// Ends a step: cells no contact pressed during it have finished their pass, and the
    /// sinkage they reached becomes their plastic state.
    pub fn end_step(&mut self) {
        let step = self.step;
        let cells = &mut self.cells;
        let mut deepened = false;
        self.in_pass.retain(|&k| {
            let c = &mut cells[k];
            if c.touched == step {
                return true;
            }
            deepened |= c.pending_m > c.max_sinkage_m;
            c.max_sinkage_m = c.max_sinkage_m.max(c.pending_m);
            c.pending_m = 0.0;
            c.touched = 0;
            false
        });
        self.revision += u64::from(deepened);
        self.step += 1;
    }
}

/// ⌊v⌋ without a libm call (the hot path marks cells every step), for |v| < 2⁶³.
fn floor_i(v: f64) -> i64 {
    let t = v as i64;
    t - i64::from(t as f64 > v)
}

/// ⌈v⌉, as [`floor_i`].
fn ceil_i(v: f64) -> i64 {
    let t = v as i64;
    t + i64::from((t as f64) < v)
}

/// v rounded half away from zero (as `f64::round`), as [`floor_i`].
fn round_i(v: f64) -> i64 {
    let a = floor_i(v.abs());
    let r = a + i64::from(v.abs() - a as f64 >= 0.5);
    if v < 0.0 { -r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bed() -> Heightfield {
        Heightfield::new(
            [0.0, 0.0],
            [0.05, 0.05],
            40,
            20,
            0.0,
            Soil::preset("dry-sand").unwrap(),
        )
    }

    #[test]
    fn integer_rounding_matches_f64() {
        for v in [
            -2.5, -1.5, -1.0, -0.7, -0.5, -0.2, 0.0, 0.2, 0.5, 0.7, 1.0, 1.5, 2.5, 3.49,
        ] {
            assert_eq!(floor_i(v) as f64, v.floor(), "{v}");
            assert_eq!(ceil_i(v) as f64, v.ceil(), "{v}");
            assert_eq!(round_i(v) as f64, v.round(), "{v}");
        }
    }

    #[test]
    fn the_largest_height_is_the_surface_farthest_from_zero() {
        assert_eq!(bed().max_abs_height_m(), 0.0);
        // A ramp from -3 m at x = 0 to +1 m at x = 2 m: its low end is the farthest.
        let ramp = bed().with_surface(|x, _| 2.0 * x - 3.0);
        assert_eq!(ramp.max_abs_height_m(), 3.0);
        let raised = Heightfield::new([0.0, 0.0], [1.0, 1.0], 2, 2, 1.5, bed().base.clone());
        assert_eq!(raised.max_abs_height_m(), 1.5);
    }

    #[test]
    fn virgin_loading_is_bekker() {
        let hf = bed();
        let soil = hf.soil_at(0.5, 0.5).clone();
        let c = hf.pressure(0.5, 0.5, 0.3, 0.02);
        assert!(c.virgin);
        assert!((c.pressure_pa - bekker::pressure(&soil, 0.3, 0.02)).abs() < 1e-9);
    }

    #[test]
    fn reloading_is_stiffer_and_meets_the_virgin_curve() {
        let mut hf = bed();
        let soil = hf.soil_at(0.5, 0.5).clone();
        hf.press(0.5, 0.5, 0.3, 0.02);
        // Still under the plate: the pass is not over and the soil is still virgin there.
        hf.end_step();
        assert!(hf.pressure(0.5, 0.5, 0.3, 0.01).virgin);
        hf.end_step();
        let pu = bekker::pressure(&soil, 0.3, 0.02);
        let at_zu = hf.pressure(0.5, 0.5, 0.3, 0.02);
        assert!((at_zu.pressure_pa - pu).abs() < 1e-9 && !at_zu.virgin);
        // Half-way back up the unloading line the pressure is p_u − k_u·Δz.
        let rebound = 0.02 / DEFAULT_UNLOADING_RATIO;
        let mid = hf.pressure(0.5, 0.5, 0.3, 0.02 - 0.5 * rebound);
        assert!((mid.pressure_pa - 0.5 * pu).abs() < 1e-6 * pu);
        // Above the rebound the plate carries nothing; the rut floor sits there.
        assert_eq!(
            hf.pressure(0.5, 0.5, 0.3, 0.02 - 1.1 * rebound).pressure_pa,
            0.0
        );
        assert!((hf.rut_surface(0.5, 0.5) + 0.02 - rebound).abs() < 1e-12);
        // Untouched soil elsewhere is still virgin.
        assert!(hf.pressure(1.5, 0.5, 0.3, 0.001).virgin);
    }

    #[test]
    fn zones_pick_their_soil() {
        let clay = Soil::preset("clay").unwrap();
        let hf = bed().with_zone(Zone {
            min: [1.0, 0.0],
            max: [2.0, 1.0],
            soil: clay.clone(),
        });
        assert_eq!(hf.soil_at(1.5, 0.5), &clay);
        assert_eq!(hf.soil_at(0.5, 0.5).name(), "dry-sand");
    }
}
