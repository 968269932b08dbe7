//! The soil-bin shoe as a plate of fixed length L carrying N = L/l grousers (paper eqs 8–18,
//! with eq 22's rule for the grousers after the first), in two readings of its pressures.
//!
//! The paper's Table 2 shoes cannot be one pitch long: a 60° V-grouser across a 280 mm shoe
//! reaches ½·b·tan α = 242 mm along the travel, more than its 90 mm spacing, and eq 22 counts
//! L/l grousers on a shoe of length L. So the shoe is a plate of length L (the DEM shoe's plate,
//! `uatv soil-bin --plate-mm`) whose N grousers l apart each have a base strip d long:
//!
//! * T1 (eq 8) on the plate base outside the grouser strips, b·(L − N·d), at the base pressure;
//! * T2 (eq 9) on the N grouser-base strips, b·N·d, at the grouser-base pressure;
//! * T3 + T4 (eq 13 with w the plate's load, as eq 23 has it for a track);
//! * T5 (eq 17) of the first grouser times 1 + N·4.93 % (eq 22: "each additional grouser
//!   contributes 4.93 % of the first"; eq 22 prints the factor as L/l, which counts the first
//!   grouser once more; it is kept as printed, as for the track in `track::grouser_thrust`).
//!
//! Both shear terms use the mean mobilisation over the whole plate length L (eq 7, j = i·x): the
//! grouser strips are spread along the plate, not bunched at its front.
//!
//! [`Reading::Printed`] takes the pressures as the paper prints them: the base carries
//! p = w/(bL) at the eq 1 sinkage z, and the grouser bases the eq 2 pressure k(z + h)ⁿ at the same
//! z, k = kc/b + kφ. The two together carry b[(L − Nd)p + Nd·k(z + h)ⁿ], more than w (on a stiff
//! sand several times w), so T2 grows beyond what the load can produce.
//! [`Reading::Equilibrium`] finds instead the depth s of the grouser tips below the surface at
//! which base and grouser bases together carry the load, b[Nd·k·sⁿ + (L − Nd)·k·(s − h)₊ⁿ] = w
//! (Bekker's eq 1 under each part, Wong §2.2). Where the tips alone carry w before the base
//! touches (s < h), only the embedded height s of each grouser pushes soil: T3 + T4 and T5 then
//! use s in place of h. This is our assumption; the paper is silent.
//! [`Reading::TipPlane`] keeps those equilibrium pressures and reads T5 differently: the sand
//! between the grousers, and ahead of the first one under the plate's overhang, is held under the
//! rigid plate and moves with it, so it fails on the plane of the grouser tips, which T1 + T2
//! already count (Bekker's grousered plate, *Theory of Land Locomotion* 1956, whose thrust is the
//! tip-plane shear and the side shear of eq 13; Wong, *Theory of Ground Vehicles* §2.4). It cannot
//! also build a Rankine passive state under the plate's pressure p, so eq 17's b·h·p·Kp is not
//! added. The one face that pushes a passive wedge is the plate's leading face, s deep (tips below
//! the undisturbed surface), into the free surface ahead: eq 17 with p = 0 and h = s, times eq 22's
//! factor as above. The DEM plates (7.5 mm grains, three packings) draw this reading's thrust
//! within 15 % on nine of Table 2's ten shoes (README, "The shoe as a plate"); eq 17's surcharge
//! term adds 4–10 % of the load, and the DEM's thrust per unit load falls with the load where
//! that term makes it rise.

use serde::Serialize;

use crate::geometry::TrackGeometry;
use crate::soil::Soil;
use crate::track::EXTRA_GROUSER_FRACTION;
use crate::{bekker, grouser, shear};

/// How the plate's base and grouser-base pressures, and its passive thrust T5, are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reading {
    /// Eq 1 at p = w/(bL) under the base and eq 2 at the same sinkage under the grouser bases,
    /// as printed: the two carry more than the load. T5 by eq 17 under p.
    Printed,
    /// Base and grouser bases together carry the load (vertical equilibrium). T5 by eq 17
    /// under the base pressure.
    Equilibrium,
    /// Vertical equilibrium, the sand under the plate failing on the grouser-tip plane: T5 only
    /// from the leading face into the free surface (eq 17 with p = 0 over the tip depth).
    TipPlane,
}

impl Reading {
    /// Every reading, the printed one first.
    pub const ALL: [Reading; 3] = [Reading::Printed, Reading::Equilibrium, Reading::TipPlane];

    /// The spelling in reports.
    pub fn name(self) -> &'static str {
        match self {
            Reading::Printed => "printed",
            Reading::Equilibrium => "equilibrium",
            Reading::TipPlane => "tip-plane",
        }
    }
}

/// The reading reports use by default: the tip plane, whose pressures carry the load the shoe is
/// given and whose thrust is the nearest of the three to the DEM plates' (nine of Table 2's ten
/// within 15 %, against four in equilibrium; README "The shoe as a plate").
pub const DEFAULT_READING: Reading = Reading::TipPlane;

/// The thrust of one plate and the pressures behind it, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlateThrust {
    /// Which reading.
    pub reading: Reading,
    /// Grousers on the plate, N = round(L/l) (at least 1).
    pub grousers: usize,
    /// Pressure under the plate base, Pa.
    pub base_pressure_pa: f64,
    /// Pressure under the grouser-base strips, Pa.
    pub grouser_base_pressure_pa: f64,
    /// Sinkage of the plate base below the undisturbed surface, m (0 while only the grousers
    /// carry the load).
    pub sinkage_m: f64,
    /// Grouser height that pushes soil, m (h, or the tips' depth when the base floats).
    pub embedded_height_m: f64,
    /// T1: shear on the plate base (eq 8), N.
    pub t1: f64,
    /// T2: shear on the grouser bases (eq 9), N.
    pub t2: f64,
    /// T3 + T4: shear on the plate and grouser sides (eq 13), N.
    pub t3_t4: f64,
    /// T5 with eq 22's factor for the grousers after the first, N.
    pub t5: f64,
    /// T = T1 + T2 + T3 + T4 + T5 (eq 18), N.
    pub thrust_n: f64,
    /// Vertical load the two pressures carry, b[(L − Nd)·p_base + Nd·p_grouser], N: the load
    /// itself under [`Reading::Equilibrium`].
    pub carried_load_n: f64,
}

/// Grousers on a plate of `geometry`: round(L/l), at least one.
pub fn grousers(geometry: &TrackGeometry) -> usize {
    ((geometry.length_m / geometry.grouser.spacing_m).round() as usize).max(1)
}

/// Depth s of the grouser tips at which b[a_t·k·sⁿ + a_b·k·(s − h)₊ⁿ] = w, m, for tip strips
/// of length `tips_m` and base length `base_m` (both m): bisection on a load that rises with s.
fn equilibrium_tip_depth(soil: &Soil, b: f64, tips_m: f64, base_m: f64, h: f64, w: f64) -> f64 {
    let carried = |s: f64| {
        b * (tips_m * bekker::pressure(soil, b, s) + base_m * bekker::pressure(soil, b, s - h))
    };
    let mut hi = h.max(1e-3);
    while carried(hi) < w && hi < 1e3 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    // 200 halvings take any bracket below 1e3 m to the last bit of f64.
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if carried(mid) < w { lo = mid } else { hi = mid }
    }
    hi
}

/// Soil thrust of a plate of `geometry` (`length_m` the plate length L, `grouser.spacing_m`
/// its grouser spacing l, `grouser.base_m` each grouser's base strip d) under vertical load
/// `load_n`, N, at slip `slip`, in `reading`.
pub fn plate_thrust(
    soil: &Soil,
    geometry: &TrackGeometry,
    load_n: f64,
    slip: f64,
    reading: Reading,
) -> PlateThrust {
    let b = geometry.width_m;
    let length = geometry.length_m;
    let n = grousers(geometry);
    let h = geometry.grouser.height_m;
    let tips = (n as f64 * geometry.grouser.base_m).min(length);
    let base = length - tips;
    // `touching`: whether the plate base meets the soil (under the printed reading it always
    // does; in equilibrium not while the grouser tips alone carry the load).
    let (p_base, p_tip, z, embedded, touching) = match reading {
        Reading::Printed => {
            let p = load_n / (b * length);
            let z = bekker::sinkage(soil, b, p);
            (p, bekker::grouser_tip_pressure(soil, b, z, h), z, h, true)
        }
        Reading::Equilibrium | Reading::TipPlane => {
            let s = equilibrium_tip_depth(soil, b, tips, base, h, load_n);
            let z = (s - h).max(0.0);
            (
                bekker::pressure(soil, b, z),
                bekker::pressure(soil, b, s),
                z,
                s.min(h),
                s > h,
            )
        }
    };
    let mobilised = shear::mean_mobilisation(soil, length, slip);
    // A base clear of the soil shears nothing, cohesion included.
    let t1 = if touching {
        b * base * shear::strength(soil, p_base) * mobilised
    } else {
        0.0
    };
    let t2 = b * tips * shear::strength(soil, p_tip) * mobilised;
    let t3_t4 = grouser::flank_shear(load_n, b, embedded);
    // The face that pushes soil, and the pressure on the surface ahead of it.
    let (face_m, surcharge_pa) = match reading {
        Reading::TipPlane => (z + embedded, 0.0),
        Reading::Printed | Reading::Equilibrium => (embedded, p_base),
    };
    let mut pushing = *geometry;
    pushing.grouser.height_m = face_m;
    let t5 = grouser::passive_thrust(soil, &pushing, surcharge_pa)
        * (1.0 + n as f64 * EXTRA_GROUSER_FRACTION);
    PlateThrust {
        reading,
        grousers: n,
        base_pressure_pa: p_base,
        grouser_base_pressure_pa: p_tip,
        sinkage_m: z,
        embedded_height_m: embedded,
        t1,
        t2,
        t3_t4,
        t5,
        thrust_n: t1 + t2 + t3_t4 + t5,
        carried_load_n: b * (base * p_base + tips * p_tip),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::GrouserGeometry;

    fn plate(length_m: f64, spacing_m: f64, height_m: f64, base_m: f64) -> TrackGeometry {
        TrackGeometry::new(
            0.28,
            length_m,
            GrouserGeometry {
                height_m,
                spacing_m,
                v_angle_rad: 0.0,
                base_m,
            },
        )
        .unwrap()
    }

    fn dry_sand() -> Soil {
        Soil::preset("dry-sand").unwrap()
    }

    #[test]
    fn equilibrium_pressures_carry_exactly_the_load() {
        let soil = dry_sand();
        for (w, h) in [(140.0, 0.015), (1000.0, 0.015), (5000.0, 0.04), (50.0, 0.0)] {
            let t = plate_thrust(
                &soil,
                &plate(0.3, 0.1, h, 0.005),
                w,
                1.0,
                Reading::Equilibrium,
            );
            assert!((t.carried_load_n / w - 1.0).abs() < 1e-9, "{w} N: {t:?}");
        }
    }

    #[test]
    fn the_printed_reading_carries_more_than_the_load() {
        let t = plate_thrust(
            &dry_sand(),
            &plate(0.3, 0.1, 0.015, 0.005),
            1000.0,
            1.0,
            Reading::Printed,
        );
        assert!(t.carried_load_n > 1000.0, "{t:?}");
        assert!((t.base_pressure_pa - 1000.0 / (0.28 * 0.3)).abs() < 1e-9);
    }

    #[test]
    fn a_light_plate_rides_on_its_grouser_tips_and_only_their_embedded_height_pushes() {
        // 20 N on three 5 mm tip strips: the tips sink less than the 15 mm grouser height.
        let t = plate_thrust(
            &dry_sand(),
            &plate(0.3, 0.1, 0.015, 0.005),
            20.0,
            1.0,
            Reading::Equilibrium,
        );
        assert_eq!(t.sinkage_m, 0.0);
        assert_eq!(t.base_pressure_pa, 0.0);
        assert_eq!(t.t1, 0.0, "a base clear of the soil shears nothing");
        assert!(
            t.embedded_height_m > 0.0 && t.embedded_height_m < 0.015,
            "{t:?}"
        );
    }

    #[test]
    fn eq_22_counts_the_grousers_of_the_plate() {
        let soil = dry_sand();
        let g = plate(0.3, 0.1, 0.015, 0.005);
        assert_eq!(grousers(&g), 3);
        let t = plate_thrust(&soil, &g, 1000.0, 1.0, Reading::Printed);
        let first = grouser::passive_thrust(&soil, &g, t.base_pressure_pa);
        assert!((t.t5 / first - (1.0 + 3.0 * 0.0493)).abs() < 1e-12);
    }

    #[test]
    fn tip_plane_t5_is_the_leading_face_pushing_into_the_free_surface() {
        let soil = dry_sand();
        let g = plate(0.3, 0.1, 0.015, 0.005);
        let t = plate_thrust(&soil, &g, 1000.0, 1.0, Reading::TipPlane);
        let e = plate_thrust(&soil, &g, 1000.0, 1.0, Reading::Equilibrium);
        assert!(t.sinkage_m > 0.0, "the base bears: {t:?}");
        // Straight grousers: eq 17 with p = 0 is ½bγs²Kp, s the tips' depth, Kp = tan²(45° + φ/2).
        let s = t.sinkage_m + t.embedded_height_m;
        let kp = (std::f64::consts::FRAC_PI_4 + 0.5 * soil.friction_angle())
            .tan()
            .powi(2);
        let free = 0.5 * 0.28 * soil.unit_weight() * s * s * kp;
        assert!((t.t5 / free - (1.0 + 3.0 * 0.0493)).abs() < 1e-9, "{t:?}");
        // Same pressures and shears as equilibrium; only the surcharge on T5 is gone.
        assert_eq!((t.t1, t.t2, t.t3_t4), (e.t1, e.t2, e.t3_t4));
        assert_eq!(t.carried_load_n, e.carried_load_n);
        assert!(t.t5 < e.t5, "{} against {}", t.t5, e.t5);
    }

    #[test]
    fn on_a_cohesionless_sand_the_tip_plane_shear_is_the_load_times_tan_phi_mobilised() {
        // With c = 0 and the base bearing, T1 + T2 = W·tan φ × the mean mobilisation over L
        // (eqs 7–9) however the load splits between base and grouser tips.
        let mut spec = dry_sand().spec().clone();
        spec.cohesion_pa = 0.0;
        let soil = Soil::new(spec).unwrap();
        for (w, h, l) in [
            (1000.0, 0.015, 0.1),
            (2000.0, 0.02, 0.05),
            (800.0, 0.01, 0.075),
        ] {
            let t = plate_thrust(&soil, &plate(0.3, l, h, 0.01), w, 1.0, Reading::TipPlane);
            assert!(t.sinkage_m > 0.0, "{t:?}");
            let expected =
                w * soil.friction_angle().tan() * shear::mean_mobilisation(&soil, 0.3, 1.0);
            assert!(((t.t1 + t.t2) / expected - 1.0).abs() < 1e-9, "{t:?}");
        }
    }

    #[test]
    fn thrust_rises_with_load_and_grouser_height_in_every_reading() {
        let soil = dry_sand();
        for r in Reading::ALL {
            let at = |w: f64, h: f64| {
                plate_thrust(&soil, &plate(0.3, 0.1, h, 0.005), w, 1.0, r).thrust_n
            };
            assert!(
                at(500.0, 0.015) < at(750.0, 0.015) && at(750.0, 0.015) < at(1000.0, 0.015),
                "{r:?}"
            );
            assert!(
                at(1000.0, 0.01) < at(1000.0, 0.015) && at(1000.0, 0.015) < at(1000.0, 0.02),
                "{r:?}"
            );
        }
    }
}
