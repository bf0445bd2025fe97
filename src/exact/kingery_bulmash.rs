//! The Kingery–Bulmash air-blast fits for a spherical free-air burst of
//! TNT (C. N. Kingery & G. Bulmash, "Airblast parameters from TNT
//! spherical air burst and hemispherical surface burst", ARBRL-TR-02555,
//! 1984; the curves of UFC 3-340-02 Fig. 2-7 and of ConWep).
//!
//! Each quantity is a polynomial in U = K0 + K1 log10 Z of log10 Y, Z =
//! R / W^(1/3) in m/kg^(1/3), one set of coefficients per range of Z, in
//! the report's metric units: the incident overpressure in kPa, the scaled
//! impulse in kPa·ms/kg^(1/3), the scaled arrival time and positive-phase
//! duration in ms/kg^(1/3). The fits hold on 0.0531 ≤ Z ≤ 40 (the
//! duration from 0.147); a Z outside a quantity's range is refused, never
//! extrapolated. The published fits jump slightly where their pieces meet
//! (the impulse by 0.4 % at Z = 0.792, the duration by 0.9 % at 0.888).

/// One piece of a fit: its range of Z, U = k[0] + k[1] log10 Z, and the
/// coefficients of log10 Y in powers of U.
struct Piece {
    z: (f64, f64),
    k: [f64; 2],
    c: &'static [f64],
}

/// A quantity's fit, its pieces in increasing Z.
struct Fit {
    name: &'static str,
    pieces: &'static [Piece],
}

const OVERPRESSURE: Fit = Fit {
    name: "peak incident overpressure",
    pieces: &[Piece {
        z: (0.0531, 40.0),
        k: [-0.214362789151, 1.35034249993],
        c: &[
            2.611368669,
            -1.69012801396,
            0.00804973591951,
            0.336743114941,
            -0.00516226351334,
            -0.0809228619888,
            -0.00478507266747,
            0.00793030472242,
            0.0007684469735,
        ],
    }],
};

const IMPULSE: Fit = Fit {
    name: "positive-phase impulse",
    pieces: &[
        Piece {
            z: (0.0531, 0.792),
            k: [2.34723921354, 3.24299066475],
            c: &[
                2.38830516757,
                -0.443749377691,
                0.168825414684,
                0.0348138030308,
                -0.010435192824,
            ],
        },
        Piece {
            z: (0.792, 40.0),
            k: [-1.75305660315, 2.30629231803],
            c: &[
                1.55197227115,
                -0.40463292088,
                -0.0142721946082,
                0.00912366316617,
                -0.0006750681404,
                -0.00800863718901,
                0.00314819515931,
                0.00152044783382,
                -0.0007470265899,
            ],
        },
    ],
};

const ARRIVAL: Fit = Fit {
    name: "arrival time",
    pieces: &[Piece {
        z: (0.0531, 40.0),
        k: [-0.253273111999, 1.37407043777],
        c: &[
            0.0720707787637,
            1.36456871214,
            -0.0570035692784,
            -0.182832224796,
            0.0118851436014,
            0.0432648687627,
            -0.0007997367834,
            -0.00436073555033,
        ],
    }],
};

const DURATION: Fit = Fit {
    name: "positive-phase duration",
    pieces: &[
        Piece {
            z: (0.147, 0.888),
            k: [2.26367268496, 5.11588554305],
            c: &[
                -0.686608550419,
                0.164953518069,
                0.127788499497,
                0.00291430135946,
                0.00187957449227,
                0.0173413962543,
                0.00269739758043,
                -0.00361976502798,
                -0.00100926577934,
            ],
        },
        Piece {
            z: (0.888, 2.28),
            k: [-1.33361206714, 9.2996288611],
            c: &[
                0.23031841078,
                -0.0297944268969,
                0.0306329542941,
                0.0183405574074,
                -0.0173964666286,
                -0.00106321963576,
                0.0056206003128,
                0.0001618217499,
                -0.0006860188944,
            ],
        },
        Piece {
            z: (2.28, 40.0),
            k: [-3.13005805346, 3.1524725364],
            c: &[
                0.621036276475,
                0.0967031995552,
                -0.00801302059667,
                0.00482705779732,
                0.00187587272287,
                -0.00246738509321,
                -0.000841116668,
                0.0006193291052,
            ],
        },
    ],
};

/// Why the fits give no value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KingeryBulmashError {
    /// The charge's mass is not positive and finite.
    #[error("the charge mass must be positive and finite (got {mass} kg)")]
    Mass {
        /// The mass, kg.
        mass: f64,
    },
    /// The distance is not positive and finite.
    #[error("the distance must be positive and finite (got {distance} m)")]
    Distance {
        /// The distance, m.
        distance: f64,
    },
    /// Z lies outside the range a quantity's fit covers.
    #[error(
        "the scaled distance Z = {z:.4} m/kg^(1/3) lies outside the {quantity} fit's range \
         [{lower}, {upper}]: the fits are not extrapolated"
    )]
    OutOfRange {
        /// The quantity.
        quantity: &'static str,
        /// The scaled distance.
        z: f64,
        /// The fit's range.
        lower: f64,
        /// The fit's range.
        upper: f64,
    },
}

impl Fit {
    /// Y at scaled distance `z`, from the piece whose range holds it (the
    /// lower piece at a join).
    fn at(&self, z: f64) -> Result<f64, KingeryBulmashError> {
        let piece = self
            .pieces
            .iter()
            .find(|piece| (piece.z.0..=piece.z.1).contains(&z))
            .ok_or(KingeryBulmashError::OutOfRange {
                quantity: self.name,
                z,
                lower: self.pieces[0].z.0,
                upper: self.pieces[self.pieces.len() - 1].z.1,
            })?;
        let u = piece.k[0] + piece.k[1] * z.log10();
        let log = piece.c.iter().rev().fold(0.0, |sum, c| sum * u + c);
        Ok(10f64.powf(log))
    }
}

/// What the fits give at one distance from a charge, in SI units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FreeAirBlast {
    /// The scaled distance Z = R / W^(1/3), m/kg^(1/3).
    pub scaled_distance: f64,
    /// The peak incident overpressure, Pa.
    pub overpressure: f64,
    /// The positive phase's impulse ∫ (p − p0)⁺ dt, Pa·s.
    pub impulse: f64,
    /// The shock's arrival time, s.
    pub arrival: f64,
    /// The positive phase's duration, s.
    pub duration: f64,
}

impl FreeAirBlast {
    /// The four figures at `distance` (m) from a spherical free-air burst
    /// of `mass` kg of TNT, by Hopkinson–Cranz scaling of the fits.
    pub fn new(mass: f64, distance: f64) -> Result<Self, KingeryBulmashError> {
        if !(mass > 0.0 && mass.is_finite()) {
            return Err(KingeryBulmashError::Mass { mass });
        }
        if !(distance > 0.0 && distance.is_finite()) {
            return Err(KingeryBulmashError::Distance { distance });
        }
        let scale = mass.cbrt();
        let z = distance / scale;
        // kPa → Pa; scaled kPa·ms → Pa·s (×1e3 ×1e-3) times W^(1/3); ms → s
        Ok(Self {
            scaled_distance: z,
            overpressure: 1e3 * OVERPRESSURE.at(z)?,
            impulse: IMPULSE.at(z)? * scale,
            arrival: 1e-3 * ARRIVAL.at(z)? * scale,
            duration: 1e-3 * DURATION.at(z)? * scale,
        })
    }
}
