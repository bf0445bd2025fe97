//! Round regions: a sphere (a disc in 2D) or a shell (an annulus) carved
//! out of the box regions it lies in.

use super::DomainSpec;
use serde::{Deserialize, Serialize};

/// A region's `shape`, e.g. `shape = { kind = "sphere", center = [0.0, 0.0],
/// radius = 0.1 }` or `{ kind = "shell", center = [0.0, 0.0], inner = 0.1,
/// outer = 0.2 }`; 2D and 3D only. A point lies in it when its distance r
/// from the centre is in [inner, outer) (a sphere's inner radius is 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    Sphere {
        center: Vec<f64>,
        radius: f64,
    },
    Shell {
        center: Vec<f64>,
        inner: f64,
        outer: f64,
    },
}

impl Shape {
    pub fn center(&self) -> &[f64] {
        match self {
            Shape::Sphere { center, .. } | Shape::Shell { center, .. } => center,
        }
    }

    /// The inner and outer radius.
    pub fn radii(&self) -> (f64, f64) {
        match *self {
            Shape::Sphere { radius, .. } => (0.0, radius),
            Shape::Shell { inner, outer, .. } => (inner, outer),
        }
    }

    pub fn contains(&self, x: &[f64]) -> bool {
        let r = super::distance(x, self.center());
        let (inner, outer) = self.radii();
        inner <= r && r < outer
    }

    /// The volume (an area in 2D).
    pub fn volume(&self, dim: usize) -> f64 {
        let ball = |r: f64| match dim {
            2 => std::f64::consts::PI * r * r,
            _ => 4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
        };
        let (inner, outer) = self.radii();
        ball(outer) - ball(inner)
    }

    /// The lower and upper corner of the bounding box.
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let outer = self.radii().1;
        let c = self.center();
        (
            c.iter().map(|c| c - outer).collect(),
            c.iter().map(|c| c + outer).collect(),
        )
    }

    /// Whether the two shapes share a volume: a shell lying wholly in the
    /// other's hole does not.
    pub fn overlaps(&self, other: &Shape) -> bool {
        let d = super::distance(self.center(), other.center());
        let ((i1, o1), (i2, o2)) = (self.radii(), other.radii());
        d < o1 + o2 && d + o1 > i2 && d + o2 > i1
    }

    /// The first violated rule, with keys inside the `shape` table.
    pub(super) fn validate(&self, dim: usize, domain: &DomainSpec) -> Result<(), (String, String)> {
        if dim == 1 {
            return Err((
                "kind".into(),
                "round regions are 2D or 3D only: in 1D use a box".into(),
            ));
        }
        super::check_axes(self.center(), dim, "center")?;
        let (inner, outer) = self.radii();
        let (key, ok) = match self {
            Shape::Sphere { .. } => ("radius", outer > 0.0 && outer.is_finite()),
            Shape::Shell { .. } => ("outer", 0.0 < inner && inner < outer && outer.is_finite()),
        };
        if !ok {
            return Err((
                key.into(),
                "the radii must be positive and finite (a shell's inner below its outer)".into(),
            ));
        }
        let (lower, upper) = self.bounds();
        if (0..dim).any(|k| lower[k] < domain.lower[k] || upper[k] > domain.upper[k]) {
            return Err((key.into(), "the shape must lie inside the domain".into()));
        }
        Ok(())
    }
}
