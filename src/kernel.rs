//! Smoothing kernels W(r, h) = σ_D / h^D · f(r/h), all with support 2h.
//!
//! Each kernel is defined once by its radial shape f(q) and f'(q); the
//! normalisation σ_D is derived from that shape by exact Gauss–Legendre
//! quadrature of ∫ f(q) q^(D-1) dq (the shapes are piecewise polynomials),
//! with nodes computed here, so no dimension-dependent constant is copied
//! from a table.

use serde::{Deserialize, Serialize};

/// Support radius in units of h, shared by every kernel.
pub const SUPPORT: f64 = 2.0;

/// The radial shape of a smoothing kernel, as a scene's `kernel.kind` names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// The paper's spiky kernel, f(q) = (2 − q)³: its gradient does not vanish
    /// at r = 0, so close pairs keep repelling.
    Spiky,
    /// Monaghan's cubic spline M4.
    Cubic,
    /// Wendland C2 (the 1D and the 2D/3D forms differ).
    WendlandC2,
    /// Wendland C4 (Dehnen & Aly 2012, Table 1; the 1D and the 2D/3D forms differ).
    WendlandC4,
    /// Schoenberg's quintic spline M6, its support 3h_M6 scaled to 2h
    /// (h = 1.5 h_M6, so η here is 1.5 times the η of its usual form).
    Quintic,
}

impl KernelKind {
    /// Every kernel shape.
    pub const ALL: [KernelKind; 5] = [
        KernelKind::Spiky,
        KernelKind::Cubic,
        KernelKind::WendlandC2,
        KernelKind::WendlandC4,
        KernelKind::Quintic,
    ];

    /// The shape's name as scene files spell it (snake_case).
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::Spiky => "spiky",
            KernelKind::Cubic => "cubic",
            KernelKind::WendlandC2 => "wendland_c2",
            KernelKind::WendlandC4 => "wendland_c4",
            KernelKind::Quintic => "quintic",
        }
    }
}

/// A kernel for dimension `D`, with its normalisation.
#[derive(Clone, Copy, Debug)]
pub struct Kernel<const D: usize> {
    kind: KernelKind,
    sigma: f64,
}

impl<const D: usize> Kernel<D> {
    /// The kernel of shape `kind`, normalised in D dimensions.
    pub fn new(kind: KernelKind) -> Self {
        let mut kernel = Self { kind, sigma: 1.0 };
        kernel.sigma = 1.0 / (unit_sphere_surface(D) * kernel.radial_moment());
        kernel
    }

    /// The kernel's shape.
    pub fn kind(&self) -> KernelKind {
        self.kind
    }

    /// f(q) and f'(q), zero outside the support.
    fn shape(&self, q: f64) -> (f64, f64) {
        if q >= SUPPORT {
            return (0.0, 0.0);
        }
        self.shape_within(q)
    }

    /// f(q) and f'(q) for q ≤ SUPPORT (every shape is exactly 0 at q = 2,
    /// where r/h may round to when r is just inside the support). Always
    /// inlined: it runs for every pair, and as a call (which the grown
    /// match of five shapes became) it costs the pair loops their registers.
    #[inline(always)]
    fn shape_within(&self, q: f64) -> (f64, f64) {
        match self.kind {
            KernelKind::Spiky => {
                let s = SUPPORT - q;
                (s * s * s, -3.0 * s * s)
            }
            KernelKind::Cubic => {
                if q < 1.0 {
                    (
                        1.0 - 1.5 * q * q + 0.75 * q * q * q,
                        -3.0 * q + 2.25 * q * q,
                    )
                } else {
                    let s = 2.0 - q;
                    (0.25 * s * s * s, -0.75 * s * s)
                }
            }
            KernelKind::WendlandC2 => {
                let s = 1.0 - 0.5 * q;
                if D == 1 {
                    // (1 − q/2)³ (1 + 3q/2)
                    (s * s * s * (1.0 + 1.5 * q), -3.0 * q * s * s)
                } else {
                    // (1 − q/2)⁴ (1 + 2q)
                    (s * s * s * s * (1.0 + 2.0 * q), -5.0 * q * s * s * s)
                }
            }
            KernelKind::WendlandC4 => {
                let (t, s) = (0.5 * q, 1.0 - 0.5 * q);
                let s4 = s * s * s * s;
                if D == 1 {
                    // (1 − t)⁵ (1 + 5t + 8t²), t = q/2
                    (
                        s4 * s * (1.0 + 5.0 * t + 8.0 * t * t),
                        -7.0 * t * (1.0 + 4.0 * t) * s4,
                    )
                } else {
                    // (1 − t)⁶ (1 + 6t + 35t²/3)
                    (
                        s4 * s * s * (1.0 + 6.0 * t + 35.0 / 3.0 * t * t),
                        -28.0 / 3.0 * t * (1.0 + 5.0 * t) * s4 * s,
                    )
                }
            }
            KernelKind::Quintic => {
                // (3 − u)⁵ − 6 (2 − u)⁵ + 15 (1 − u)⁵, each term where positive, u = 1.5 q
                let u = 1.5 * q;
                let (mut f, mut df) = (0.0, 0.0);
                for (weight, edge) in [(1.0, 3.0), (-6.0, 2.0), (15.0, 1.0)] {
                    let s: f64 = edge - u;
                    if s > 0.0 {
                        let s4 = s * s * s * s;
                        f += weight * s4 * s;
                        df -= 7.5 * weight * s4;
                    }
                }
                (f, df)
            }
        }
    }

    /// Points in (0, SUPPORT) where the shape changes polynomial piece.
    fn breakpoints(&self) -> &'static [f64] {
        match self.kind {
            KernelKind::Cubic => &[1.0],
            KernelKind::Quintic => &[2.0 / 3.0, 4.0 / 3.0],
            KernelKind::Spiky | KernelKind::WendlandC2 | KernelKind::WendlandC4 => &[],
        }
    }

    /// ∫₀² f(q) q^(D−1) dq, exact for the polynomial pieces.
    fn radial_moment(&self) -> f64 {
        // exact to degree 15: shapes have degree ≤ 8, times q²
        let rule = gauss_legendre(8);
        let mut edges = vec![0.0];
        edges.extend_from_slice(self.breakpoints());
        edges.push(SUPPORT);
        edges
            .windows(2)
            .map(|piece| {
                let (a, b) = (piece[0], piece[1]);
                let half = 0.5 * (b - a);
                let mid = 0.5 * (a + b);
                rule.iter()
                    .map(|&(t, w)| {
                        let q = mid + half * t;
                        w * half * self.shape(q).0 * q.powi(D as i32 - 1)
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    /// The kernel at smoothing length h, with 1/h and the normalisation
    /// worked out once for the many pairs that share h.
    #[inline]
    pub fn at(&self, h: f64) -> KernelAt<D> {
        let inv_h = 1.0 / h;
        let value_scale = self.sigma * inv_h.powi(D as i32);
        KernelAt {
            kernel: *self,
            support: SUPPORT * h,
            inv_h,
            value_scale,
            derivative_scale: value_scale * inv_h,
        }
    }

    /// W(r, h).
    #[inline]
    pub fn value(&self, r: f64, h: f64) -> f64 {
        self.at(h).value(r)
    }

    /// ∂W/∂r: the gradient is r̂ times this.
    #[inline]
    pub fn derivative(&self, r: f64, h: f64) -> f64 {
        self.at(h).derivative(r)
    }

    /// W and ∂W/∂h together, for the density and grad-h (Ω) sums.
    #[inline]
    pub fn value_and_h_derivative(&self, r: f64, h: f64) -> (f64, f64) {
        self.at(h).value_and_h_derivative(r)
    }
}

/// A kernel at one smoothing length (see `Kernel::at`).
#[derive(Clone, Copy, Debug)]
pub struct KernelAt<const D: usize> {
    kernel: Kernel<D>,
    /// 2h: r/h rounded from r · (1/h) may fall just short of 2 at r = 2h,
    /// so the support is tested on r itself.
    support: f64,
    inv_h: f64,
    /// σ_D / h^D and σ_D / h^(D+1).
    value_scale: f64,
    derivative_scale: f64,
}

impl<const D: usize> KernelAt<D> {
    /// f(q) and f'(q) at q = r/h, zero outside the support.
    #[inline(always)]
    fn shape(&self, r: f64) -> (f64, f64) {
        if r >= self.support {
            return (0.0, 0.0);
        }
        self.kernel.shape_within(r * self.inv_h)
    }

    /// W(r, h).
    #[inline]
    pub fn value(&self, r: f64) -> f64 {
        self.value_scale * self.shape(r).0
    }

    /// ∂W/∂r: the gradient is r̂ times this.
    #[inline]
    pub fn derivative(&self, r: f64) -> f64 {
        self.derivative_scale * self.shape(r).1
    }

    /// W and ∂W/∂r together.
    #[inline]
    pub fn value_and_derivative(&self, r: f64) -> (f64, f64) {
        let (f, df) = self.shape(r);
        (self.value_scale * f, self.derivative_scale * df)
    }

    /// W and ∂W/∂h together, for the density and grad-h (Ω) sums.
    #[inline]
    pub fn value_and_h_derivative(&self, r: f64) -> (f64, f64) {
        let q = r * self.inv_h;
        let (f, df) = self.shape(r);
        (
            self.value_scale * f,
            -self.derivative_scale * (D as f64 * f + q * df),
        )
    }
}

/// The n-point Gauss–Legendre rule on [−1, 1] as (node, weight), exact for
/// polynomials of degree 2n − 1: each node by Newton's method on P_n from
/// the Chebyshev-like first guess, P_n by its three-term recurrence.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let mut x = (std::f64::consts::PI * (k as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 0.0;
            for _ in 0..100 {
                let (mut p, mut p_before) = (1.0, 0.0);
                for m in 1..=n {
                    let m = m as f64;
                    (p, p_before) = (((2.0 * m - 1.0) * x * p - (m - 1.0) * p_before) / m, p);
                }
                derivative = n as f64 * (x * p - p_before) / (x * x - 1.0);
                let step = p / derivative;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * derivative * derivative))
        })
        .collect()
}

/// Surface of the unit sphere in D dimensions: 2, 2π, 4π.
fn unit_sphere_surface(d: usize) -> f64 {
    match d {
        1 => 2.0,
        2 => 2.0 * std::f64::consts::PI,
        3 => 4.0 * std::f64::consts::PI,
        _ => panic!("dimension {d} is not supported"),
    }
}
