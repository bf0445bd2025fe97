//! The viscosity's switch: a coefficient α_i per particle, in place of one
//! α for all, that rises where the flow converges and decays elsewhere, so
//! that shocks keep their viscosity and smooth flow sheds it. The pair uses
//! ᾱ_ij = ½ (α_i + α_j), which keeps the pair force antisymmetric (momentum
//! and energy are conserved as with a fixed α). The viscosity's `alpha` is
//! the largest value, α_max.
//!
//! - Morris & Monaghan (1997, J. Comput. Phys. 136, 41), in the bounded form
//!   of Rosswog et al. (2000, A&A 360, 171):
//!   dα/dt = −(α − α_min)/τ + max(−∇·v, 0)(α_max − α), τ = h/(σ c), σ = `decay`
//!   (0.1 by default, their value).
//! - Cullen & Dehnen (2010, MNRAS 408, 669): α rises at once to
//!   α_loc = α_max H² A / (v_sig² + H² A), A = ξ max(−d(∇·v)/dt, 0), where
//!   H = 2h is their smoothing length (the support radius): the rate at which
//!   the flow starts to converge sees a shock before it arrives. Below α_loc
//!   α decays toward it with τ = H / (2ℓ v_sig), ℓ = `decay` (0.05 by
//!   default, their value). The limiter ξ = |2(1−R)⁴∇·v|² / (|2(1−R)⁴∇·v|² +
//!   tr(S Sᵀ)), with S the traceless shear of ∇v and R = Σ_j sign(∇·v_j)
//!   m_j W_ij / ρ_i over the
//!   neighbours j ≠ i, keeps α low in shearing flow (a vortex). ∇v is the
//!   plain SPH estimate, Σ_j (m_j/ρ_i)(v_j − v_i) ⊗ ∇W_ij(h_i), not their
//!   higher-order one, and d(∇·v)/dt is the difference of the last two
//!   force passes.
//!
//! On a radius (`geometry`) ∇v is the line's ∂v/∂r, and the axes around
//! the radius add their strain v/r: ∇·v = ∂v/∂r + (j − 1) v/r, and the
//! shear counts them among its D axes.

use super::switch::{relax, Advance, Bounds, Coefficients};
use super::{Context, Evaluation, Pair};
use crate::kernel::SUPPORT;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// `[effects.viscosity] switch = { kind = "...", alpha_min = ..., decay = ... }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ViscositySwitchSpec {
    /// Morris & Monaghan: α rises with the convergence −∇·v and decays elsewhere.
    MorrisMonaghan {
        /// α_min, the value α decays toward.
        alpha_min: f64,
        /// σ of the decay time τ = h/(σ c) (0.1 by default).
        #[serde(default = "morris_monaghan_decay")]
        decay: f64,
    },
    /// Cullen & Dehnen: α rises at once to α_loc where the flow starts to converge.
    CullenDehnen {
        /// α_min, the lowest α.
        alpha_min: f64,
        /// ℓ of the decay time τ = H / (2ℓ v_sig) (0.05 by default).
        #[serde(default = "cullen_dehnen_decay")]
        decay: f64,
    },
}

fn morris_monaghan_decay() -> f64 {
    0.1
}

fn cullen_dehnen_decay() -> f64 {
    0.05
}

impl ViscositySwitchSpec {
    /// The first rule the switch breaks, given the viscosity's `alpha`, as (key, reason).
    pub fn validate(&self, alpha: f64) -> Result<(), (String, String)> {
        let (alpha_min, decay) = self.parameters();
        super::switch::validate(alpha_min, alpha, decay)
    }

    fn parameters(&self) -> (f64, f64) {
        match *self {
            Self::MorrisMonaghan { alpha_min, decay } | Self::CullenDehnen { alpha_min, decay } => {
                (alpha_min, decay)
            }
        }
    }

    /// The switch between `alpha_min` and the viscosity's `alpha`.
    pub fn build(&self, alpha: f64, context: &Context) -> ViscositySwitch {
        let (min, decay) = self.parameters();
        ViscositySwitch {
            rule: match self {
                Self::MorrisMonaghan { .. } => Rule::MorrisMonaghan,
                Self::CullenDehnen { .. } => Rule::CullenDehnen,
            },
            bounds: Bounds { min, max: alpha },
            decay,
            coefficients: Coefficients::default(),
            dim: 0,
            // a radius's v/r strain, once per axis around it
            hoop_axes: match context.dim {
                1 => context.geometry.exponent() - 1,
                _ => 0,
            },
            flow: Vec::new(),
            flow_before: Vec::new(),
            interval_before: Vec::new(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Rule {
    MorrisMonaghan,
    CullenDehnen,
}

/// The viscosity's switch: each particle's α_i and the flow that drives it.
#[derive(Clone, Debug, PartialEq)]
pub struct ViscositySwitch {
    rule: Rule,
    bounds: Bounds,
    decay: f64,
    coefficients: Coefficients,
    /// The dimension, for the traceless part of the shear.
    dim: usize,
    /// On a radius, the axes around it (1 on a cylinder's, 2 on a
    /// sphere's), each strained at v/r: ∇·v = ∂v/∂r + (j − 1) v/r.
    hoop_axes: usize,
    /// What the latest force pass measured of each particle's flow.
    flow: Vec<Flow>,
    /// The one before, for d(∇·v)/dt.
    flow_before: Vec<Flow>,
    /// Per particle, the time between its force passes of `flow_before`
    /// and `flow` (`None` before it has had two).
    interval_before: Vec<Option<f64>>,
}

/// A particle's flow as its force pass measured it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flow {
    divergence: f64,
    /// tr(S Sᵀ) of the traceless shear S.
    shear: f64,
    /// Σ_(j≠i) sign(∇·v_j) m_j W_ij / ρ_i, with the neighbours' ∇·v of the pass before.
    sign_weight: f64,
    /// max_j (½ (c_i + c_j) − min(0, w_ij)).
    signal: f64,
}

/// What the force pass sums over a particle's pairs.
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct FlowSum {
    /// ∂v^a/∂x^b.
    gradient: [[f64; 3]; 3],
    /// On a radius, the particle's own v/r (set with each pair).
    hoop: f64,
    sign_weight: f64,
    signal: f64,
}

impl ViscositySwitch {
    /// ᾱ_ij of a pair.
    #[inline]
    pub fn pair_alpha<const D: usize>(&self, pair: &Pair<D>) -> f64 {
        self.coefficients.pair_mean(pair.i, pair.source_j)
    }

    /// α_i after `dt` from α, by the rule.
    fn advance(&self, i: usize, alpha: f64, dt: f64, h: f64, c: f64) -> f64 {
        let flow = self.flow[i];
        match self.rule {
            Rule::MorrisMonaghan => relax(
                alpha,
                dt,
                self.decay * c / h,
                (-flow.divergence).max(0.0),
                self.bounds,
            ),
            Rule::CullenDehnen => {
                let convergence_rate = self.interval_before[i].map_or(0.0, |interval| {
                    (-(flow.divergence - self.flow_before[i].divergence) / interval).max(0.0)
                });
                let limited = (2.0 * (1.0 - flow.sign_weight).powi(4) * flow.divergence).powi(2);
                let limiter = if limited > 0.0 {
                    limited / (limited + flow.shear)
                } else {
                    0.0
                };
                let support = SUPPORT * h;
                let a = support * support * limiter * convergence_rate;
                let local = if a > 0.0 {
                    self.bounds.max * a / (flow.signal * flow.signal + a)
                } else {
                    0.0
                }
                .max(self.bounds.min);
                if alpha <= local {
                    local
                } else {
                    let decay_rate = 2.0 * self.decay * flow.signal / support;
                    relax(
                        alpha,
                        dt,
                        decay_rate,
                        0.0,
                        Bounds {
                            min: local,
                            ..self.bounds
                        },
                    )
                }
            }
        }
    }
}

/// The switch's part in the viscosity's hooks (the viscosity calls them).
impl ViscositySwitch {
    /// Allocates each particle's α and flow.
    pub fn start<const D: usize>(&mut self, particles: &Particles<D>) {
        let n = particles.len();
        self.coefficients = Coefficients::new(n, self.bounds);
        self.dim = D;
        self.flow = vec![Flow::default(); n];
        self.flow_before = self.flow.clone();
        self.interval_before = vec![None; n];
    }

    /// Advances the evaluated particles' α to the evaluation's time, with
    /// what their latest force pass measured, and keeps their flow for the
    /// rate of change of ∇·v.
    pub fn before_density<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        particles: &Particles<D>,
    ) {
        self.advance_coefficients(evaluation, Advance::Evaluated, particles);
        for (i, (before, interval)) in self
            .flow_before
            .iter_mut()
            .zip(&mut self.interval_before)
            .enumerate()
        {
            if let Some(dt) = evaluation.elapsed(i) {
                (*before, *interval) = (self.flow[i], Some(dt));
            }
        }
    }

    /// Advances the coefficients of the particles `which` names (the
    /// viscosity calls it after the density pass for those it reads).
    pub fn advance_coefficients<const D: usize>(
        &mut self,
        evaluation: &Evaluation,
        which: Advance,
        particles: &Particles<D>,
    ) {
        let mut coefficients = std::mem::take(&mut self.coefficients);
        coefficients.advance(evaluation, which, |i, alpha, dt| {
            self.advance(i, alpha, dt, particles.h[i], particles.c[i])
        });
        self.coefficients = coefficients;
    }

    /// Adds the pair to what the particle's flow sums.
    #[inline]
    pub fn pair<const D: usize>(&self, pair: &Pair<D>, sum: &mut FlowSum) {
        let p = pair.particles;
        let (i, j) = (pair.i, pair.j);
        let weight = p.m[j] / pair.rho_i;
        let dv = p.v[j] - p.v[i];
        for a in 0..D {
            for b in 0..D {
                sum.gradient[a][b] += weight * dv[a] * pair.f_i * pair.unit[b];
            }
        }
        if self.hoop_axes > 0 {
            sum.hoop = p.v[i][0] / p.x[i][0];
        }
        let approach = 0.5 * (pair.c_i + p.c[j]) - pair.w.min(0.0);
        sum.signal = sum.signal.max(approach);
        if self.rule == Rule::CullenDehnen {
            let divergence = self.flow[pair.source_j].divergence;
            let sign = if divergence == 0.0 {
                0.0
            } else {
                divergence.signum()
            };
            sum.sign_weight += sign * weight * pair.value_i;
        }
    }

    /// Keeps the flow that particle i's pairs measured.
    pub fn record_pairs(&mut self, i: usize, sum: FlowSum) {
        let g = sum.gradient;
        let (dim, hoop_axes) = (self.dim, self.hoop_axes);
        let mut divergence: f64 = (0..dim).map(|a| g[a][a]).sum();
        if hoop_axes > 0 {
            divergence += hoop_axes as f64 * sum.hoop;
        }
        // tr(S Sᵀ) of S = ½ (∇v + ∇vᵀ) − (∇·v / D) I, D counting the
        // axes around a radius
        let isotropic_share = divergence / (dim + hoop_axes) as f64;
        let mut shear: f64 = (0..dim)
            .flat_map(|a| (0..dim).map(move |b| (a, b)))
            .map(|(a, b)| {
                let isotropic = if a == b { isotropic_share } else { 0.0 };
                let s = 0.5 * (g[a][b] + g[b][a]) - isotropic;
                s * s
            })
            .sum();
        if hoop_axes > 0 {
            shear += hoop_axes as f64 * (sum.hoop - isotropic_share).powi(2);
        }
        self.flow[i] = Flow {
            divergence,
            shear,
            sign_weight: sum.sign_weight,
            signal: sum.signal,
        };
    }

    /// α_i, as the output column `alpha_viscosity`.
    pub fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
        out.push(("alpha_viscosity".into(), self.coefficients.alpha.clone()));
    }
}
