//! Properties of the smoothing kernels, each checked against an independent
//! computation: normalisation by Cartesian midpoint sums, derivatives by
//! finite differences, and closed-form constants derived by hand.

use blastsph::kernel::{Kernel, KernelKind, SUPPORT};
use std::f64::consts::PI;

/// A smoothing length other than 1, so that the h-scaling is exercised.
const H: f64 = 0.37;

/// Smoothing lengths for the pointwise checks.
const HS: [f64; 4] = [0.37, 1.0, 0.013, 4.2];

/// Radii q = r/h in (0, 2) for the pointwise checks: a uniform grid that
/// stays away from 0, from the support edge and from the cubic's breakpoint
/// q = 1 (by more than the finite-difference step).
fn sample_q() -> impl Iterator<Item = f64> {
    (1..400)
        .map(|i| SUPPORT * i as f64 / 400.0)
        .filter(|q| (q - 1.0).abs() > 1e-3)
}

/// Collects failed checks, so that one run reports every kernel and
/// dimension that is wrong (with its worst few cases), not just the first.
#[derive(Default)]
struct Failures {
    /// (kernel, dimension) → number of failures and the first few messages.
    groups: Vec<(KernelKind, usize, usize, Vec<String>)>,
}

impl Failures {
    fn check(&mut self, ok: bool, kind: KernelKind, d: usize, message: impl FnOnce() -> String) {
        if ok {
            return;
        }
        let index = match self.groups.iter().position(|g| g.0 == kind && g.1 == d) {
            Some(index) => index,
            None => {
                self.groups.push((kind, d, 0, Vec::new()));
                self.groups.len() - 1
            }
        };
        let group = &mut self.groups[index];
        group.2 += 1;
        if group.3.len() < 3 {
            group.3.push(message());
        }
    }

    fn finish(self, what: &str) {
        if self.groups.is_empty() {
            return;
        }
        let mut report = format!("{what} fails for:");
        for (kind, d, count, messages) in &self.groups {
            report += &format!("\n  {} in {d}D ({count} failed cases), e.g.", kind.name());
            for message in messages {
                report += &format!("\n    {message}");
            }
        }
        panic!("{report}");
    }
}

/// ∫ W dV by a midpoint sum on a Cartesian grid of `cells` cells per axis
/// over the positive orthant [0, 2h]^D, times 2^D by symmetry. This is the
/// full-box midpoint rule over [−2h, 2h]^D with an even number of cells, and
/// shares nothing with the kernel's own radial Gauss–Legendre normalisation
/// (in particular not the unit-sphere surface). The kernels are C² at the
/// support edge, so the sum converges fast: measured errors are ≤ 2e-9
/// (spiky, limited by its cusp at r = 0) and ≤ 1e-12 for the others at the
/// resolutions of `quadrature_setup`.
fn cartesian_integral<const D: usize>(cells: usize, mut f: impl FnMut(f64) -> f64, h: f64) -> f64 {
    let radius = SUPPORT * h;
    let step = radius / cells as f64;
    let mid = |i: usize| (i as f64 + 0.5) * step;
    let mut sum = 0.0;
    match D {
        1 => {
            for i in 0..cells {
                sum += f(mid(i));
            }
        }
        2 => {
            for i in 0..cells {
                let x2 = mid(i) * mid(i);
                let mut row = 0.0;
                for j in 0..cells {
                    let r2 = x2 + mid(j) * mid(j);
                    if r2 < radius * radius {
                        row += f(r2.sqrt());
                    }
                }
                sum += row;
            }
        }
        3 => {
            for i in 0..cells {
                let x2 = mid(i) * mid(i);
                for j in 0..cells {
                    let xy2 = x2 + mid(j) * mid(j);
                    if xy2 >= radius * radius {
                        break;
                    }
                    let mut row = 0.0;
                    for k in 0..cells {
                        let r2 = xy2 + mid(k) * mid(k);
                        if r2 >= radius * radius {
                            break;
                        }
                        row += f(r2.sqrt());
                    }
                    sum += row;
                }
            }
        }
        _ => unreachable!(),
    }
    sum * (2.0 * step).powi(D as i32)
}

/// (cells per axis, tolerance on |∫W dV − 1|) for each dimension.
fn quadrature_setup(d: usize) -> (usize, f64) {
    match d {
        1 => (20_000, 1e-8),
        2 => (1_000, 1e-8),
        3 => (150, 1e-7),
        _ => unreachable!(),
    }
}

fn check_normalisation<const D: usize>() {
    let (cells, tolerance) = quadrature_setup(D);
    let mut failures = Failures::default();
    for kind in KernelKind::ALL {
        let kernel = Kernel::<D>::new(kind);
        for h in [H, 1.9] {
            let integral = cartesian_integral::<D>(cells, |r| kernel.value(r, h), h);
            failures.check((integral - 1.0).abs() < tolerance, kind, D, || {
                format!(
                    "h = {h}: ∫W dV = {integral:.12}, off by {:.3e} (tolerance {tolerance:e})",
                    integral - 1.0
                )
            });
        }
    }
    failures.finish("∫W dV = 1");
}

#[test]
fn normalisation_1d() {
    check_normalisation::<1>();
}

#[test]
fn normalisation_2d() {
    check_normalisation::<2>();
}

#[test]
fn normalisation_3d() {
    check_normalisation::<3>();
}

/// Since ∫W(r, h) dV = 1 for every h, ∫∂W/∂h dV = 0.
fn check_h_derivative_integrates_to_zero<const D: usize>(failures: &mut Failures) {
    let (cells, tolerance) = quadrature_setup(D);
    for kind in KernelKind::ALL {
        let kernel = Kernel::<D>::new(kind);
        let integral = cartesian_integral::<D>(cells, |r| kernel.value_and_h_derivative(r, H).1, H);
        // ∂W/∂h is of order W/h, so scale the tolerance by 1/h.
        failures.check(integral.abs() < tolerance / H, kind, D, || {
            format!(
                "h = {H}: ∫∂W/∂h dV = {integral:.3e}, should vanish (tolerance {:.1e})",
                tolerance / H
            )
        });
    }
}

#[test]
fn h_derivative_integrates_to_zero() {
    let mut failures = Failures::default();
    check_h_derivative_integrates_to_zero::<1>(&mut failures);
    check_h_derivative_integrates_to_zero::<2>(&mut failures);
    check_h_derivative_integrates_to_zero::<3>(&mut failures);
    failures.finish("∫∂W/∂h dV = 0");
}

/// The largest |∂W/∂r| over the support, sampled finely: the scale for the
/// absolute part of the gradient tolerance.
fn max_abs_derivative<const D: usize>(kernel: &Kernel<D>, h: f64) -> f64 {
    (0..=4000)
        .map(|i| kernel.derivative(SUPPORT * h * i as f64 / 4000.0, h).abs())
        .fold(0.0, f64::max)
}

fn check_gradient<const D: usize>() {
    let mut failures = Failures::default();
    for kind in KernelKind::ALL {
        let kernel = Kernel::<D>::new(kind);
        for h in HS {
            let scale = max_abs_derivative(&kernel, h);
            assert!(scale > 0.0);
            let step = 1e-5 * h;
            for q in sample_q() {
                let r = q * h;
                let fd = (kernel.value(r + step, h) - kernel.value(r - step, h)) / (2.0 * step);
                let exact = kernel.derivative(r, h);
                failures.check((exact - fd).abs() <= 1e-7 * scale, kind, D, || {
                    format!(
                        "h = {h}, q = {q}: dW/dr = {exact:.10e}, finite difference {fd:.10e} (ratio {:.6})",
                        exact / fd
                    )
                });
            }
        }
    }
    failures.finish("dW/dr = finite difference of W in r");
}

#[test]
fn gradient_matches_finite_difference_1d() {
    check_gradient::<1>();
}

#[test]
fn gradient_matches_finite_difference_2d() {
    check_gradient::<2>();
}

#[test]
fn gradient_matches_finite_difference_3d() {
    check_gradient::<3>();
}

/// The cubic spline is C²: W and dW/dr are continuous across q = 1.
#[test]
fn cubic_is_smooth_at_its_breakpoint() {
    fn check<const D: usize>() {
        let kernel = Kernel::<D>::new(KernelKind::Cubic);
        let scale = max_abs_derivative(&kernel, H);
        let eps = 1e-9 * H;
        let (below, above) = (H - eps, H + eps);
        let w_scale = kernel.value(0.0, H);
        assert!((kernel.value(below, H) - kernel.value(above, H)).abs() < 1e-7 * w_scale);
        assert!((kernel.derivative(below, H) - kernel.derivative(above, H)).abs() < 1e-7 * scale);
    }
    check::<1>();
    check::<2>();
    check::<3>();
}

fn check_h_derivative<const D: usize>() {
    let mut failures = Failures::default();
    for kind in KernelKind::ALL {
        let kernel = Kernel::<D>::new(kind);
        for h in HS {
            // ∂W/∂h is of order D·W/h + |∂W/∂r|·r/h; use the value at the
            // centre and the steepest slope for the absolute tolerance scale.
            let scale = (D as f64 * kernel.value(0.0, h)
                + SUPPORT * h * max_abs_derivative(&kernel, h))
                / h;
            let step = 1e-5 * h;
            for q in sample_q().chain([0.0]) {
                let r = q * h;
                let (w, dw_dh) = kernel.value_and_h_derivative(r, h);
                let value = kernel.value(r, h);
                assert!(
                    (w - value).abs() <= 1e-15 * value.abs(),
                    "{} in {D}D, h = {h}, q = {q}: value_and_h_derivative gives W = {w:e}, value() {value:e}",
                    kind.name()
                );
                let fd = (kernel.value(r, h + step) - kernel.value(r, h - step)) / (2.0 * step);
                failures.check((dw_dh - fd).abs() <= 1e-7 * scale, kind, D, || {
                    format!("h = {h}, q = {q}: ∂W/∂h = {dw_dh:.10e}, finite difference {fd:.10e}")
                });
            }
        }
    }
    failures.finish("∂W/∂h = finite difference of W in h");
}

#[test]
fn h_derivative_matches_finite_difference_1d() {
    check_h_derivative::<1>();
}

#[test]
fn h_derivative_matches_finite_difference_2d() {
    check_h_derivative::<2>();
}

#[test]
fn h_derivative_matches_finite_difference_3d() {
    check_h_derivative::<3>();
}

fn check_compact_support<const D: usize>() {
    for kind in KernelKind::ALL {
        let kernel = Kernel::<D>::new(kind);
        for h in HS {
            let edge = SUPPORT * h;
            // On and beyond the support: everything vanishes.
            for r in [
                edge,
                edge * (1.0 + 1e-12),
                edge + 1e-300,
                1.01 * edge,
                2.5 * edge,
                1e3 * edge,
                1e300,
            ] {
                let name = kind.name();
                assert_eq!(kernel.value(r, h), 0.0, "{name} in {D}D: W({r}, {h}) ≠ 0");
                assert_eq!(
                    kernel.derivative(r, h),
                    0.0,
                    "{name} in {D}D: dW/dr({r}, {h}) ≠ 0"
                );
                let (w, dw_dh) = kernel.value_and_h_derivative(r, h);
                assert_eq!(
                    (w, dw_dh),
                    (0.0, 0.0),
                    "{name} in {D}D: (W, ∂W/∂h)({r}, {h}) ≠ 0"
                );
            }
            // Inside: positive, non-increasing in r, with a non-positive slope,
            // and going to zero continuously at the edge.
            let samples = 5000;
            let mut previous = f64::INFINITY;
            for i in 0..samples {
                let r = edge * i as f64 / samples as f64;
                let w = kernel.value(r, h);
                let slope = kernel.derivative(r, h);
                assert!(
                    w > 0.0,
                    "{} in {D}D: W({r}, {h}) = {w:e} is not positive",
                    kind.name()
                );
                assert!(
                    w <= previous,
                    "{} in {D}D: W increases from {previous:e} to {w:e} at r = {r}, h = {h}",
                    kind.name()
                );
                assert!(
                    slope <= 0.0,
                    "{} in {D}D: dW/dr({r}, {h}) = {slope:e} > 0",
                    kind.name()
                );
                if i > 0 {
                    assert!(
                        w < previous,
                        "{} in {D}D: W is flat at r = {r}, h = {h}",
                        kind.name()
                    );
                    assert!(
                        slope < 0.0,
                        "{} in {D}D: dW/dr({r}, {h}) = 0 inside the support",
                        kind.name()
                    );
                }
                previous = w;
            }
            let near_edge = kernel.value(edge * (1.0 - 1e-6), h);
            assert!(near_edge < 1e-12 * kernel.value(0.0, h));
        }
    }
}

#[test]
fn compact_support_positive_and_decreasing() {
    check_compact_support::<1>();
    check_compact_support::<2>();
    check_compact_support::<3>();
}

/// The spiky kernel W = C_D (R − r)³ with R = 2h, where C_D follows from
/// ∫ W dV = 1 by hand:
///   1D: 2 ∫₀ᴿ (R−r)³ dr = R⁴/2          → C = 2/R⁴
///   2D: ∫₀ᴿ 2πr (R−r)³ dr = πR⁵/10      → C = 10/(πR⁵)
///   3D: ∫₀ᴿ 4πr² (R−r)³ dr = πR⁶/15     → C = 15/(πR⁶)
fn spiky_constant(d: usize, h: f64) -> f64 {
    let support = SUPPORT * h;
    match d {
        1 => 2.0 / support.powi(4),
        2 => 10.0 / (PI * support.powi(5)),
        3 => 15.0 / (PI * support.powi(6)),
        _ => unreachable!(),
    }
}

fn check_spiky_closed_form<const D: usize>() {
    let kernel = Kernel::<D>::new(KernelKind::Spiky);
    for h in HS {
        let c = spiky_constant(D, h);
        let support = SUPPORT * h;
        let centre = c * support.powi(3);
        let got = kernel.value(0.0, h);
        assert!(
            (got - centre).abs() <= 1e-13 * centre,
            "spiky in {D}D, h = {h}: W(0) = {got:.15e}, closed form {centre:.15e}"
        );
        for q in sample_q() {
            let r = q * h;
            let s = support - r;
            let (w, dw) = (c * s * s * s, -3.0 * c * s * s);
            assert!(
                (kernel.value(r, h) - w).abs() <= 1e-12 * centre,
                "spiky in {D}D: W({r}, {h})"
            );
            assert!(
                (kernel.derivative(r, h) - dw).abs() <= 1e-12 * 3.0 * c * support * support,
                "spiky in {D}D: dW/dr({r}, {h})"
            );
        }
        // The gradient does not vanish at r = 0: that is the point of the kernel.
        let slope0 = kernel.derivative(0.0, h);
        let expected = -3.0 * c * support * support;
        assert!((slope0 - expected).abs() <= 1e-13 * expected.abs());
    }
}

#[test]
fn spiky_matches_closed_form() {
    check_spiky_closed_form::<1>();
    check_spiky_closed_form::<2>();
    check_spiky_closed_form::<3>();
}

/// W(0, h) for the cubic spline and Wendland C2 against the standard
/// literature normalisations (Monaghan 1992; Dehnen & Aly 2012, support 2h):
///   cubic:   σ = 2/3, 10/(7π), 1/π,        W(0) = σ/h^D
///   Wendland C2 (1D form (1−q/2)³(1+3q/2), 2D/3D form (1−q/2)⁴(1+2q)):
///            σ = 5/8, 7/(4π), 21/(16π),    W(0) = σ/h^D
#[test]
fn every_normalisation_matches_the_literature() {
    fn check<const D: usize>(kind: KernelKind, sigma: f64) {
        let kernel = Kernel::<D>::new(kind);
        for h in HS {
            let expected = sigma / h.powi(D as i32);
            let got = kernel.value(0.0, h);
            assert!(
                (got - expected).abs() <= 1e-13 * expected,
                "{} in {D}D, h = {h}: W(0) = {got:.15e}, literature {expected:.15e}",
                kind.name()
            );
        }
    }
    check::<1>(KernelKind::Cubic, 2.0 / 3.0);
    check::<2>(KernelKind::Cubic, 10.0 / (7.0 * PI));
    check::<3>(KernelKind::Cubic, 1.0 / PI);
    check::<1>(KernelKind::WendlandC2, 5.0 / 8.0);
    check::<2>(KernelKind::WendlandC2, 7.0 / (4.0 * PI));
    check::<3>(KernelKind::WendlandC2, 21.0 / (16.0 * PI));
    // Dehnen & Aly (2012), Table 1, for the support H = 2h: σ_H / 2^D
    check::<1>(KernelKind::WendlandC4, 3.0 / 2.0 / 2.0);
    check::<2>(KernelKind::WendlandC4, 9.0 / PI / 4.0);
    check::<3>(KernelKind::WendlandC4, 495.0 / (32.0 * PI) / 8.0);
    // M6 with support 3 h_M6 (Price 2012, J. Comput. Phys. 231, 759, §2.5):
    // 1/120, 7/(478π), 1/(120π), times 1.5^D for h = 1.5 h_M6, times its
    // shape at the centre, 3⁵ − 6·2⁵ + 15 = 66
    check::<1>(KernelKind::Quintic, 66.0 * 1.5 / 120.0);
    check::<2>(KernelKind::Quintic, 66.0 * 2.25 * 7.0 / (478.0 * PI));
    check::<3>(KernelKind::Quintic, 66.0 * 3.375 / (120.0 * PI));
}

#[test]
fn every_kernel_is_listed_once() {
    let mut names: Vec<&str> = KernelKind::ALL.iter().map(|k| k.name()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 5);
    for kind in KernelKind::ALL {
        assert_eq!(Kernel::<2>::new(kind).kind(), kind);
    }
}
