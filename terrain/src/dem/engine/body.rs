//! Rigid surfaces that particles touch: fixed walls (planes) and rigid bodies built from
//! boxes, each with a pose and velocity the caller prescribes and the contact force and
//! torque it receives, read back after every step.

use super::contact::{ContactLaw, Geometry};
use super::vec3::{Rot3, V3};

/// A surface primitive in its body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// The half-space behind a plane: particles stay on the side `normal` points to.
    Plane {
        /// A point of the plane, m (body frame).
        point: V3,
        /// Unit normal into the particle side (body frame).
        normal: V3,
    },
    /// A solid box.
    Box {
        /// Centre, m (body frame).
        center: V3,
        /// Orientation of the box axes in the body frame.
        rot: Rot3,
        /// Half edge lengths along the box axes, m.
        half: V3,
    },
}

/// A rigid body with prescribed motion, SI units, world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    /// Reference point (origin of the body frame), m.
    pub position: V3,
    /// Body-to-world rotation.
    pub rotation: Rot3,
    /// Velocity of the reference point, m/s.
    pub velocity: V3,
    /// Angular velocity, rad/s.
    pub angular_velocity: V3,
    /// Velocity of the surface material relative to the rigid motion, m/s (world frame):
    /// a conveyor or track belt whose surface slides along the body (zero for a solid).
    /// Only its part tangent to a contact acts there: a belt slides over its plate, it does
    /// not move through the plate's end faces (where it wraps round the idlers).
    pub surface_velocity: V3,
    /// Its surfaces.
    pub shapes: Vec<Shape>,
    /// Contact law between particles and this body.
    pub law: ContactLaw,
    /// Total contact force from the particles at the last evaluation, N.
    pub force: V3,
    /// Total contact torque about `position` at the last evaluation, N·m.
    pub torque: V3,
}

/// Where a particle touches a shape (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Touch {
    /// Unit normal from the surface to the particle centre.
    pub normal: V3,
    /// Overlap, m.
    pub overlap: f64,
    /// The contact point on the surface, m.
    pub point: V3,
}

impl RigidBody {
    /// A body at rest at `position` with identity rotation.
    pub fn new(position: V3, shapes: Vec<Shape>, law: ContactLaw) -> Self {
        Self {
            position,
            rotation: Rot3::IDENTITY,
            velocity: V3::ZERO,
            angular_velocity: V3::ZERO,
            surface_velocity: V3::ZERO,
            shapes,
            law,
            force: V3::ZERO,
            torque: V3::ZERO,
        }
    }

    /// Velocity of the body's surface at world point `p` where the contact normal is the
    /// unit `normal`, m/s: the rigid motion plus the tangential part of `surface_velocity`.
    pub fn point_velocity(&self, p: V3, normal: V3) -> V3 {
        let s = self.surface_velocity;
        self.velocity + self.angular_velocity.cross(p - self.position) + s - normal * s.dot(normal)
    }

    /// Its shapes in world coordinates at the current pose.
    pub(crate) fn placed(&self) -> Vec<Placed> {
        self.shapes
            .iter()
            .map(|s| match *s {
                Shape::Plane { point, normal } => Placed::Plane {
                    point: self.position + self.rotation.apply(point),
                    normal: self.rotation.apply(normal),
                },
                Shape::Box { center, rot, half } => Placed::Box {
                    center: self.position + self.rotation.apply(center),
                    rot: self.rotation.then(&rot),
                    half,
                },
            })
            .collect()
    }
}

/// A shape transformed to world coordinates, computed once per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Placed {
    Plane { point: V3, normal: V3 },
    Box { center: V3, rot: Rot3, half: V3 },
}

impl Placed {
    /// World-frame box around the shape grown by `margin` m; `None` for an unbounded plane.
    pub(crate) fn bounds(&self, margin: f64) -> Option<(V3, V3)> {
        match *self {
            Placed::Plane { .. } => None,
            Placed::Box { center, rot, half } => {
                let e = |row: V3| {
                    row.x.abs() * half.x + row.y.abs() * half.y + row.z.abs() * half.z + margin
                };
                let ext = V3::new(e(rot.rows[0]), e(rot.rows[1]), e(rot.rows[2]));
                Some((center - ext, center + ext))
            }
        }
    }

    /// True when a sphere of radius `reach` at `c` overlaps the shape.
    pub(crate) fn within(&self, c: V3, reach: f64) -> bool {
        self.touch(c, reach).is_some()
    }

    /// The contact of a sphere (centre `c`, radius `r`) with the shape, if they overlap.
    pub(crate) fn touch(&self, c: V3, r: f64) -> Option<Touch> {
        match *self {
            Placed::Plane { point, normal } => {
                let overlap = r - (c - point).dot(normal);
                (overlap > 0.0).then(|| Touch {
                    normal,
                    overlap,
                    point: c - normal * (r - overlap),
                })
            }
            Placed::Box { center, rot, half } => {
                let q = rot.apply_inverse(c - center);
                let clamped = V3::new(
                    q.x.clamp(-half.x, half.x),
                    q.y.clamp(-half.y, half.y),
                    q.z.clamp(-half.z, half.z),
                );
                let d = q - clamped;
                let dist = d.norm();
                let (n_local, overlap, p_local) = if dist > 0.0 {
                    if dist >= r {
                        return None;
                    }
                    (d * (1.0 / dist), r - dist, clamped)
                } else {
                    // Centre inside the box: push out through the nearest face.
                    let gaps = [half.x - q.x.abs(), half.y - q.y.abs(), half.z - q.z.abs()];
                    let axis = (0..3)
                        .min_by(|&a, &b| gaps[a].total_cmp(&gaps[b]))
                        .unwrap_or(0);
                    let mut n = [0.0; 3];
                    n[axis] = q.to_array()[axis].signum();
                    let mut p = q.to_array();
                    p[axis] = n[axis] * half.to_array()[axis];
                    (
                        V3::new(n[0], n[1], n[2]),
                        r + gaps[axis],
                        V3::new(p[0], p[1], p[2]),
                    )
                };
                Some(Touch {
                    normal: rot.apply(n_local),
                    overlap,
                    point: center + rot.apply(p_local),
                })
            }
        }
    }
}

/// Contact geometry of a particle (radius `r`, mass `m`, inertia `inertia`) on a rigid
/// surface: R* = r, m* = m, Iᵣ = I + m·r² (the surface's terms vanish).
pub(crate) fn surface_geometry(t: &Touch, r: f64, m: f64, inertia: f64) -> Geometry {
    Geometry {
        normal: t.normal,
        overlap: t.overlap,
        r_star: r,
        m_star: m,
        arm_i: (r - t.overlap).max(0.0),
        arm_j: 0.0,
        rolling_inertia: inertia + m * r * r,
    }
}
