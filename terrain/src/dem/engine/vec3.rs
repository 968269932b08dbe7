//! A small 3-vector for the DEM kernels, generic over its lane type: `V3` (one f64 per
//! component) everywhere, and four contacts side by side (`Vec3<F64x4>`) in the pair kernel.

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use super::lanes::Lane;

/// A 3-vector of lanes `T`; components in whatever SI unit the owner states.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct Vec3<T> {
    /// x component.
    pub x: T,
    /// y component.
    pub y: T,
    /// z component.
    pub z: T,
}

/// A 3-vector of f64.
pub type V3 = Vec3<f64>;

impl<T> Vec3<T> {
    /// Builds a vector from its components.
    pub const fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }
}

impl<T: Lane> Vec3<T> {
    /// Dot product.
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Cross product.
    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        Self::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }

    /// Squared length.
    #[inline(always)]
    pub fn norm2(self) -> T {
        self.dot(self)
    }

    /// Length.
    #[inline(always)]
    pub fn norm(self) -> T {
        self.norm2().sqrt()
    }

    /// The zero vector.
    #[inline(always)]
    pub fn zero() -> Self {
        let z = T::splat(0.0);
        Self::new(z, z, z)
    }

    /// Per lane: `t` where `mask` is set, else `f`.
    #[inline(always)]
    pub fn select(mask: T::Mask, t: Self, f: Self) -> Self {
        Self::new(
            T::select(mask, t.x, f.x),
            T::select(mask, t.y, f.y),
            T::select(mask, t.z, f.z),
        )
    }
}

impl V3 {
    /// The zero vector.
    pub const ZERO: V3 = V3::new(0.0, 0.0, 0.0);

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

impl<T: Lane> Add for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Lane> Sub for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<T: Lane> Neg for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

impl<T: Lane> Mul<T> for Vec3<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: T) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}

impl<T: Lane> AddAssign for Vec3<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Lane> SubAssign for Vec3<T> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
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

    /// Rotation by `angle` rad about the world y axis (right-handed: +x turns towards −z).
    pub fn about_y(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Rot3 {
            rows: [
                V3::new(c, 0.0, s),
                V3::new(0.0, 1.0, 0.0),
                V3::new(-s, 0.0, c),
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
