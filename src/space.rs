//! Fixed-size vectors over f64 for any dimension `D` (1, 2 or 3).

use std::ops::{Add, AddAssign, Index, IndexMut, Mul, Neg, Sub, SubAssign};

/// A vector in D dimensions: a position, a velocity, a displacement.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Vector<const D: usize>(pub [f64; D]);

// SAFETY: a transparent wrapper of D f64s: no padding, and any bits are a
// value (what a pass's results need to cross between processes as bytes).
unsafe impl<const D: usize> bytemuck::Zeroable for Vector<D> {}
unsafe impl<const D: usize> bytemuck::Pod for Vector<D> {}

impl<const D: usize> Default for Vector<D> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<const D: usize> Vector<D> {
    /// The zero vector.
    pub const fn zero() -> Self {
        Self([0.0; D])
    }

    /// The vector of the first D values of `values` (which must hold at least D).
    pub fn from_slice(values: &[f64]) -> Self {
        let mut v = Self::zero();
        v.0.copy_from_slice(&values[..D]);
        v
    }

    /// The dot product.
    pub fn dot(&self, other: &Self) -> f64 {
        let mut sum = 0.0;
        for k in 0..D {
            sum += self.0[k] * other.0[k];
        }
        sum
    }

    /// The squared Euclidean norm.
    pub fn norm_squared(&self) -> f64 {
        self.dot(self)
    }

    /// The Euclidean norm.
    #[inline]
    pub fn norm(&self) -> f64 {
        // |x| exactly in 1D, without the square root on the pair loops' path
        if D == 1 {
            self.0[0].abs()
        } else {
            self.norm_squared().sqrt()
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|c| c.is_finite())
    }

    /// The cross product of the vectors padded to 3D: (0, 0, z) in 2D,
    /// zero in 1D, where there is no rotation.
    pub fn cross(&self, other: &Self) -> [f64; 3] {
        let pad =
            |v: &Self| std::array::from_fn::<f64, 3, _>(|k| v.0.get(k).copied().unwrap_or(0.0));
        let (a, b) = (pad(self), pad(other));
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
}

/// total += scale × add, for the 3-vectors of angular momentum and torque.
pub fn accumulate(total: &mut [f64; 3], add: [f64; 3], scale: f64) {
    for (t, a) in total.iter_mut().zip(add) {
        *t += scale * a;
    }
}

impl<const D: usize> Add for Vector<D> {
    type Output = Self;
    fn add(mut self, rhs: Self) -> Self {
        self += rhs;
        self
    }
}

impl<const D: usize> Sub for Vector<D> {
    type Output = Self;
    fn sub(mut self, rhs: Self) -> Self {
        self -= rhs;
        self
    }
}

impl<const D: usize> AddAssign for Vector<D> {
    fn add_assign(&mut self, rhs: Self) {
        for k in 0..D {
            self.0[k] += rhs.0[k];
        }
    }
}

impl<const D: usize> SubAssign for Vector<D> {
    fn sub_assign(&mut self, rhs: Self) {
        for k in 0..D {
            self.0[k] -= rhs.0[k];
        }
    }
}

impl<const D: usize> Mul<f64> for Vector<D> {
    type Output = Self;
    fn mul(mut self, s: f64) -> Self {
        for c in &mut self.0 {
            *c *= s;
        }
        self
    }
}

impl<const D: usize> Neg for Vector<D> {
    type Output = Self;
    fn neg(self) -> Self {
        self * -1.0
    }
}

impl<const D: usize> Index<usize> for Vector<D> {
    type Output = f64;
    fn index(&self, k: usize) -> &f64 {
        &self.0[k]
    }
}

impl<const D: usize> IndexMut<usize> for Vector<D> {
    fn index_mut(&mut self, k: usize) -> &mut f64 {
        &mut self.0[k]
    }
}
