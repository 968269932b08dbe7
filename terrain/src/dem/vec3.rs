//! A small 3-vector for the DEM kernels (f64, no SIMD, `Copy`).

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 3-vector; components in whatever SI unit the owner states.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct V3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}

impl V3 {
    /// The zero vector.
    pub const ZERO: V3 = V3::new(0.0, 0.0, 0.0);

    /// Builds a vector from its components.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x, y, z }
    }

    /// Dot product.
    pub fn dot(self, o: V3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Cross product.
    pub fn cross(self, o: V3) -> V3 {
        V3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }

    /// Squared length.
    pub fn norm2(self) -> f64 {
        self.dot(self)
    }

    /// Length.
    pub fn norm(self) -> f64 {
        self.norm2().sqrt()
    }

    /// Component-wise minimum.
    pub fn min(self, o: V3) -> V3 {
        V3::new(self.x.min(o.x), self.y.min(o.y), self.z.min(o.z))
    }

    /// Component-wise maximum.
    pub fn max(self, o: V3) -> V3 {
        V3::new(self.x.max(o.x), self.y.max(o.y), self.z.max(o.z))
    }

    /// The components as an array.
    pub fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
}

impl Add for V3 {
    type Output = V3;
    fn add(self, o: V3) -> V3 {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl Sub for V3 {
    type Output = V3;
    fn sub(self, o: V3) -> V3 {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Neg for V3 {
    type Output = V3;
    fn neg(self) -> V3 {
        V3::new(-self.x, -self.y, -self.z)
    }
}

impl Mul<f64> for V3 {
    type Output = V3;
    fn mul(self, s: f64) -> V3 {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
}

impl AddAssign for V3 {
    fn add_assign(&mut self, o: V3) {
        *self = *self + o;
    }
}

impl SubAssign for V3 {
    fn sub_assign(&mut self, o: V3) {
        *self = *self - o;
    }
}

/// A rotation as a 3×3 orthonormal matrix (rows), mapping body-local to world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rot3 {
    /// Matrix rows.
    pub rows: [V3; 3],
}

impl Rot3 {
    /// No rotation.
    pub const IDENTITY: Rot3 = Rot3 {
        rows: [
            V3::new(1.0, 0.0, 0.0),
            V3::new(0.0, 1.0, 0.0),
            V3::new(0.0, 0.0, 1.0),
        ],
    };

    /// Rotation by `angle` rad about the world z axis (right-handed).
    pub fn about_z(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Rot3 {
            rows: [
                V3::new(c, -s, 0.0),
                V3::new(s, c, 0.0),
                V3::new(0.0, 0.0, 1.0),
            ],
        }
    }

    /// `self · v` (local to world).
    pub fn apply(&self, v: V3) -> V3 {
        V3::new(
            self.rows[0].dot(v),
            self.rows[1].dot(v),
            self.rows[2].dot(v),
        )
    }

    /// `selfᵀ · v` (world to local).
    pub fn apply_inverse(&self, v: V3) -> V3 {
        let [a, b, c] = self.rows;
        a * v.x + b * v.y + c * v.z
    }

    /// The product `self · o` (apply `o` first).
    pub fn then(&self, o: &Rot3) -> Rot3 {
        let col = |k: usize| {
            V3::new(
                o.rows[0].to_array()[k],
                o.rows[1].to_array()[k],
                o.rows[2].to_array()[k],
            )
        };
        let (c0, c1, c2) = (col(0), col(1), col(2));
        let row = |r: V3| V3::new(r.dot(c0), r.dot(c1), r.dot(c2));
        Rot3 {
            rows: [row(self.rows[0]), row(self.rows[1]), row(self.rows[2])],
        }
    }
}
