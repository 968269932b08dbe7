//! Grouser geometry shared by the drag-test shoe and the patch belt: checks and boxes.

use crate::dem::{Rot3, Shape, V3};
use crate::error::{ParamError, check_range};

/// Checks a grouser's height h (0–0.5 m), V-angle α (0–80°) and thickness (0.1 mm up to
/// `thickness_max` = (limit m, what the limit is)) for the spec named `owner`; the error names
/// the field and its range. Shared by the drag-test shoe and the DEM patch belt.
pub(super) fn check_grouser(
    owner: &str,
    height_m: f64,
    v_angle_rad: f64,
    thickness_m: f64,
    thickness_max: (f64, &str),
) -> Result<(), ParamError> {
    check_range(owner, "grouser_height_m", height_m, 0.0, 0.5, "m")?;
    check_range(
        owner,
        "v_angle_rad",
        v_angle_rad,
        0.0,
        80f64.to_radians(),
        "rad (0 ..= 80°)",
    )?;
    check_range(
        owner,
        "grouser_thickness_m",
        thickness_m,
        1e-4,
        thickness_max.0,
        thickness_max.1,
    )?;
    Ok(())
}

/// Pushes the boxes of one grouser centred at `x` along the drag, m, under a plate: `width`,
/// `height` and `thickness`, m, straight for `v_angle` 0, else two ribs at ±`v_angle` (rad;
/// its sign sets which way the V points along x).
pub(super) fn push_grouser(
    shapes: &mut Vec<Shape>,
    x: f64,
    width: f64,
    height: f64,
    thickness: f64,
    v_angle: f64,
) {
    let (b, h, t, a) = (width, height, thickness, v_angle);
    if a == 0.0 {
        shapes.push(Shape::Box {
            center: V3::new(x, 0.0, -0.5 * h),
            rot: Rot3::IDENTITY,
            half: V3::new(0.5 * t, 0.5 * b, 0.5 * h),
        });
    } else {
        // Each rib spans half the width; its centre sits at y = ±b/4 and, with the apex at
        // x − (b/4)·tan α, at x so the V is centred on its pitch.
        for side in [-1.0, 1.0] {
            shapes.push(Shape::Box {
                center: V3::new(x, side * 0.25 * b, -0.5 * h),
                rot: Rot3::about_z(-side * a),
                half: V3::new(0.5 * t, 0.25 * b / a.cos(), 0.5 * h),
            });
        }
    }
}
