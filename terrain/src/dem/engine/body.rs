//! Rigid surfaces that particles touch: fixed walls (planes) and rigid bodies built from
//! boxes and half-cylinder idlers, each with a pose and velocity the caller prescribes and
//! the contact force and torque it receives, read back after every step.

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
    /// The front (or rear) half of a solid cylinder whose axis is the body's y axis: a track's
    /// idler, round which the belt wraps. Its other half is left to the body's other shapes
    /// (the plate behind the idler), so that the two do not both push a particle at the
    /// tangent line where the ground run meets the idler.
    Idler {
        /// Point of the axis midway along it, m (body frame).
        center: V3,
        /// Radius, m.
        radius: f64,
        /// Half length along the axis (half the belt width), m.
        half_width: f64,
        /// +1: the half towards +x (a front idler); −1: towards −x (a rear one).
        facing: f64,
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
    /// The contact force split by shape (as `shapes`) and by the face of it that the
    /// particles touched ([`Face`]) at the last evaluation, N: the split that tells which part
    /// of a body (a grouser's front, the plate's underside, its flanks) carries the force.
    pub face_force: Vec<[V3; FACES]>,
}

/// Faces a shape's contacts are split by.
pub const FACES: usize = 6;

/// The face of a shape a contact acts on: the axis of the shape's own frame (a box's axes, an
/// idler's body axes) its outward normal lies nearest, with its sign; a plane has one face,
/// counted as `PosZ`. A particle on an edge or corner counts on the face its normal leans to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// Normal nearest −x (the rear face, for a shape moving along +x).
    NegX = 0,
    /// Normal nearest +x (the front face).
    PosX = 1,
    /// Normal nearest −y.
    NegY = 2,
    /// Normal nearest +y.
    PosY = 3,
    /// Normal nearest −z (the underside).
    NegZ = 4,
    /// Normal nearest +z (the top).
    PosZ = 5,
}

impl Face {
    /// The face whose axis the unit normal `n` (shape frame) lies nearest.
    fn of(n: V3) -> Face {
        let (ax, ay, az) = (n.x.abs(), n.y.abs(), n.z.abs());
        if ax >= ay && ax >= az {
            if n.x < 0.0 { Face::NegX } else { Face::PosX }
        } else if ay >= az {
            if n.y < 0.0 { Face::NegY } else { Face::PosY }
        } else if n.z < 0.0 {
            Face::NegZ
        } else {
            Face::PosZ
        }
    }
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
    /// The shape's face it acts on.
    pub face: Face,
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
            face_force: Vec::new(),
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
                Shape::Idler {
                    center,
                    radius,
                    half_width,
                    facing,
                } => Placed::Idler {
                    center: self.position + self.rotation.apply(center),
                    rot: self.rotation,
                    radius,
                    half_width,
                    facing,
                },
            })
            .collect()
    }
}

/// A shape transformed to world coordinates, computed once per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Placed {
    Plane {
        point: V3,
        normal: V3,
    },
    Box {
        center: V3,
        rot: Rot3,
        half: V3,
    },
    Idler {
        center: V3,
        rot: Rot3,
        radius: f64,
        half_width: f64,
        facing: f64,
    },
}

/// The eight corners of the box `center`, `rot`, `half` (world frame), m.
fn corners(center: V3, rot: &Rot3, half: V3) -> impl Iterator<Item = V3> + '_ {
    (0..8).map(move |k| {
        let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
        center
            + rot.apply(V3::new(
                sign(1) * half.x,
                sign(2) * half.y,
                sign(4) * half.z,
            ))
    })
}

impl Placed {
    /// The box that holds the shape (its own for a box, the whole cylinder's for an idler):
    /// centre, orientation, half edges; `None` for a plane.
    fn hull(&self) -> Option<(V3, Rot3, V3)> {
        match *self {
            Placed::Plane { .. } => None,
            Placed::Box { center, rot, half } => Some((center, rot, half)),
            Placed::Idler {
                center,
                rot,
                radius,
                half_width,
                ..
            } => Some((center, rot, V3::new(radius, half_width, radius))),
        }
    }

    /// How far any point of the shape `then` (the same shape placed earlier) has moved to
    /// reach this placement, at most, m (∞ when the shapes differ in kind or size). A rigid
    /// displacement is affine in the point, so its largest norm over a box is at a corner;
    /// an idler lies inside its hull, whose corners bound it.
    pub(crate) fn displacement(&self, then: &Placed) -> f64 {
        match (*self, *then) {
            (
                Placed::Plane { point, normal },
                Placed::Plane {
                    point: p0,
                    normal: n0,
                },
            ) if normal == n0 => (point - p0).dot(normal).abs(),
            (Placed::Plane { .. }, _) | (_, Placed::Plane { .. }) => f64::INFINITY,
            (a, b) => {
                let same = match (a, b) {
                    (Placed::Box { half, .. }, Placed::Box { half: h0, .. }) => half == h0,
                    (
                        Placed::Idler {
                            radius,
                            half_width,
                            facing,
                            ..
                        },
                        Placed::Idler {
                            radius: r0,
                            half_width: w0,
                            facing: f0,
                            ..
                        },
                    ) => radius == r0 && half_width == w0 && facing == f0,
                    _ => false,
                };
                match (same, a.hull(), b.hull()) {
                    (true, Some((c, r, h)), Some((c0, r0, h0))) => corners(c, &r, h)
                        .zip(corners(c0, &r0, h0))
                        .map(|(p, q)| (p - q).norm())
                        .fold(0.0, f64::max),
                    _ => f64::INFINITY,
                }
            }
        }
    }

    /// World-frame box around the shape grown by `margin` m; `None` for an unbounded plane.
    pub(crate) fn bounds(&self, margin: f64) -> Option<(V3, V3)> {
        match self.hull() {
            None => None,
            Some((center, rot, half)) => {
                let e = |row: V3| {
                    row.x.abs() * half.x + row.y.abs() * half.y + row.z.abs() * half.z + margin
                };
                let ext = V3::new(e(rot.rows[0]), e(rot.rows[1]), e(rot.rows[2]));
                Some((center - ext, center + ext))
            }
        }
    }

    /// True when a sphere of radius `reach` at `c` overlaps the shape; for an idler, the
    /// whole cylinder (a sphere behind its axis plane touches nothing of it, but may move in
    /// front of the plane: the candidate searches need a test that grows with the reach).
    pub(crate) fn within(&self, c: V3, reach: f64) -> bool {
        match *self {
            Placed::Idler {
                center,
                rot,
                radius,
                half_width,
                ..
            } => {
                let q = rot.apply_inverse(c - center);
                let radial = ((q.x * q.x + q.z * q.z).sqrt() - radius).max(0.0);
                let end = (q.y.abs() - half_width).max(0.0);
                radial * radial + end * end < reach * reach
            }
            _ => self.touch(c, reach).is_some(),
        }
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
                    face: Face::PosZ,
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
                    face: Face::of(n_local),
                })
            }
            Placed::Idler {
                center,
                rot,
                radius,
                half_width,
                facing,
            } => {
                let q = rot.apply_inverse(c - center);
                if facing * q.x < 0.0 {
                    return None;
                }
                let (rho, y) = (V3::new(q.x, 0.0, q.z), q.y.clamp(-half_width, half_width));
                let d = rho.norm();
                let k = if d > radius { radius / d } else { 1.0 };
                let nearest = V3::new(rho.x * k, y, rho.z * k);
                let diff = q - nearest;
                let dist = diff.norm();
                let (n_local, overlap, p_local) = if dist > 0.0 {
                    if dist >= r {
                        return None;
                    }
                    (diff * (1.0 / dist), r - dist, nearest)
                } else {
                    // Centre inside: out through the round face or the nearer end.
                    let (radial, end) = (radius - d, half_width - q.y.abs());
                    if radial <= end {
                        let n = if d > 0.0 {
                            rho * (1.0 / d)
                        } else {
                            V3::new(facing, 0.0, 0.0)
                        };
                        (n, r + radial, V3::new(n.x * radius, q.y, n.z * radius))
                    } else {
                        let side = if q.y < 0.0 { -1.0 } else { 1.0 };
                        (
                            V3::new(0.0, side, 0.0),
                            r + end,
                            V3::new(q.x, side * half_width, q.z),
                        )
                    }
                };
                Some(Touch {
                    normal: rot.apply(n_local),
                    overlap,
                    point: center + rot.apply(p_local),
                    face: Face::of(n_local),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A contact counts on the face of the box's own frame it touches, whatever the box's
    /// turn: a V-rib turned 30° about z is pushed on its front face by a particle ahead of it
    /// along its own x, not along the body's.
    #[test]
    fn a_touch_counts_on_the_face_of_the_shape_it_touches() {
        let rot = Rot3::about_z(30f64.to_radians());
        let b = Placed::Box {
            center: V3::ZERO,
            rot,
            half: V3::new(0.005, 0.1, 0.01),
        };
        let r = 0.004;
        let at = |local: V3| b.touch(rot.apply(local), r).map(|t| t.face);
        assert_eq!(at(V3::new(0.008, 0.0, 0.0)), Some(Face::PosX));
        assert_eq!(at(V3::new(-0.008, 0.02, 0.0)), Some(Face::NegX));
        assert_eq!(at(V3::new(0.0, 0.103, 0.0)), Some(Face::PosY));
        assert_eq!(at(V3::new(0.0, -0.05, -0.013)), Some(Face::NegZ));
        assert_eq!(at(V3::new(0.0, 0.0, 0.013)), Some(Face::PosZ));
        let floor = Placed::Plane {
            point: V3::ZERO,
            normal: V3::new(0.0, 0.0, 1.0),
        };
        assert_eq!(
            floor.touch(V3::new(0.0, 0.0, 0.003), r).map(|t| t.face),
            Some(Face::PosZ)
        );
    }
}
