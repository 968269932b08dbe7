//! Range checks of the numbers in a URDF (origins, axes, limits, inertials, visual sizes).
//!
//! Each check returns a message that states the value and the allowed range; the loader adds
//! the file and the element. Every comparison is written so that NaN fails it.

use crate::urdf::{Inertial, VisualBox};

/// Largest |coordinate| of a joint origin, centre of mass or visual origin, m: a vehicle of a
/// few metres with generous margin; past it a typo, not a design.
pub const POSITION_M: f64 = 100.0;
/// Largest link mass, kg (exclusive).
pub const MASS_KG: f64 = 1e6;
/// Largest principal moment of inertia, kg·m²: the heaviest link at the farthest position.
pub const INERTIA_KG_M2: f64 = MASS_KG * POSITION_M * POSITION_M;
/// Largest visual edge length, m.
pub const SIZE_M: f64 = 100.0;
/// What counts as zero for a rotation or a product of inertia that must vanish.
const ZERO: f64 = 1e-12;

/// `xyz` finite with every |coordinate| <= [`POSITION_M`], m.
pub fn position(xyz: [f64; 3]) -> Result<[f64; 3], String> {
    if xyz.iter().all(|v| v.abs() <= POSITION_M) {
        Ok(xyz)
    } else {
        Err(format!(
            "xyz = {xyz:?}: allowed finite, each within -{POSITION_M} ..= {POSITION_M} m"
        ))
    }
}

/// `rpy` finite, each within ±2π rad.
pub fn angles(rpy: [f64; 3]) -> Result<[f64; 3], String> {
    let tau = std::f64::consts::TAU;
    if rpy.iter().all(|r| r.abs() <= tau) {
        Ok(rpy)
    } else {
        Err(format!(
            "rpy = {rpy:?}: allowed finite, each within -{tau} ..= {tau} rad"
        ))
    }
}

/// `rpy` zero: the loader builds frames from translations only.
pub fn no_rotation(rpy: [f64; 3]) -> Result<(), String> {
    if rpy.iter().all(|r| r.abs() <= ZERO) {
        Ok(())
    } else {
        Err(format!("rpy = {rpy:?}: allowed 0 0 0 only"))
    }
}

/// The joint axis is +y or −y (track pitch).
pub fn pitch_axis(a: [f64; 3]) -> Result<(), String> {
    if a[0].abs() + a[2].abs() <= 1e-9 && (a[1].abs() - 1.0).abs() <= 1e-9 {
        Ok(())
    } else {
        Err(format!("must be 0 1 0 (pitch about y), got {a:?}"))
    }
}

/// Pitch limits (lower, upper), rad: lower < 0 < upper spanning less than π, and the effort
/// and velocity limits finite and >= 0 (the drivetrain is in the sidecar; these only must
/// make sense to other URDF tools).
pub fn pitch_limits(l: &urdf_rs::JointLimit) -> Result<(f64, f64), String> {
    let (lo, hi) = (l.lower, l.upper);
    if !(lo < 0.0 && hi > 0.0 && hi - lo < std::f64::consts::PI) {
        return Err(format!(
            "need lower < 0 < upper, span < π rad, got {lo}..{hi}"
        ));
    }
    for (name, v) in [("effort", l.effort), ("velocity", l.velocity)] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(format!("{name} = {v}: allowed finite and >= 0"));
        }
    }
    Ok((lo, hi))
}

/// Mass properties of link `name`: mass in (0, [`MASS_KG`]) kg, the centre of mass within
/// [`POSITION_M`], no rotation of the inertia frame, zero products and principal moments in
/// (0, [`INERTIA_KG_M2`]] that obey the triangle inequality (a positive definite tensor of a
/// real body).
pub fn inertial(name: &str, i: &urdf_rs::Inertial) -> Result<Inertial, String> {
    let m = i.mass.value;
    if !(m > 0.0 && m < MASS_KG) {
        return Err(format!(
            "<mass> of '{name}' must be in (0, {MASS_KG}) kg, got {m} (a missing <inertial> reads as 0)"
        ));
    }
    let t = &i.inertia;
    if ![t.ixy, t.ixz, t.iyz].iter().all(|p| p.abs() <= ZERO) {
        return Err(format!(
            "<inertia> products ixy, ixz, iyz must be 0 (principal axes), got {:?}",
            [t.ixy, t.ixz, t.iyz]
        ));
    }
    let d = [t.ixx, t.iyy, t.izz];
    let positive = d.iter().all(|v| *v > 0.0 && *v <= INERTIA_KG_M2);
    if !(positive && d[0] + d[1] >= d[2] && d[1] + d[2] >= d[0] && d[0] + d[2] >= d[1]) {
        return Err(format!(
            "<inertia> moments must be in (0, {INERTIA_KG_M2:e}] kg·m² and obey the triangle \
             inequality, got {d:?}"
        ));
    }
    no_rotation(*i.origin.rpy).map_err(|m| format!("<origin> {m}"))?;
    let com_m = position(*i.origin.xyz).map_err(|m| format!("<origin> {m}"))?;
    Ok(Inertial {
        mass_kg: m,
        com_m,
        inertia_kg_m2: d,
    })
}

/// A link's visuals as boxes (see [`VisualBox`]), each edge in (0, [`SIZE_M`]] m with a
/// finite origin; meshes are skipped.
pub fn visual_boxes(link: &urdf_rs::Link) -> Result<Vec<VisualBox>, String> {
    let mut boxes = Vec::new();
    for (k, v) in link.visual.iter().enumerate() {
        let size_m = match &v.geometry {
            urdf_rs::Geometry::Box { size } => **size,
            urdf_rs::Geometry::Cylinder { radius, length } => [2.0 * radius, 2.0 * radius, *length],
            urdf_rs::Geometry::Capsule { radius, length } => {
                [2.0 * radius, 2.0 * radius, length + 2.0 * radius]
            }
            urdf_rs::Geometry::Sphere { radius } => [2.0 * radius; 3],
            urdf_rs::Geometry::Mesh { .. } => continue,
        };
        let at = |m: String| format!("<visual> {k}: {m}");
        if !size_m.iter().all(|s| *s > 0.0 && *s <= SIZE_M) {
            return Err(at(format!(
                "<geometry> extent {size_m:?}: allowed each in (0, {SIZE_M}] m"
            )));
        }
        boxes.push(VisualBox {
            origin_m: position(*v.origin.xyz).map_err(|m| at(format!("<origin> {m}")))?,
            rpy_rad: angles(*v.origin.rpy).map_err(|m| at(format!("<origin> {m}")))?,
            size_m,
        });
    }
    Ok(boxes)
}
