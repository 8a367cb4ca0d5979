//! Readings of the paper's printed tables: named transformations of the design's factors,
//! applied to every run (and to the verification run) before it is simulated. They test
//! hypotheses about the paper (docs/repose.md, "Results and investigation"); they are not
//! corrections of the data: the tables stay as printed, the reading is named in every output,
//! and the repose test sees only the factors it produces.

use crate::study::experiments::repose::ReposeFactors;
use crate::{Result, SandfishError};

/// One reading of the printed design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DesignReading {
    /// The tables as printed: E and H static, F and J rolling friction, K as printed.
    AsPrinted,
    /// The friction columns exchanged (docs/repose.md, finding 4). The paper prints E =
    /// particle–particle static friction (0.2–1.2) and F = rolling friction (0.1–0.7), H and J
    /// the same for particle–steel; its own responses behave as if the labels were the other way
    /// round. E ↔ F always, H ↔ J as well when `particle_wall`.
    SwappedFriction { particle_wall: bool },
    /// Every surface energy K × the factor (1: the paper's values; 0 runs the sets without
    /// cohesion, to separate the frictional response from the JKR one).
    SurfaceEnergyScaled(f64),
}

impl DesignReading {
    /// The friction reading named `printed`, `swapped-pp` (E ↔ F) or `swapped-all` (E ↔ F and
    /// H ↔ J).
    pub fn friction_from_name(name: &str) -> Result<Self> {
        match name {
            "printed" => Ok(Self::AsPrinted),
            "swapped-pp" => Ok(Self::SwappedFriction {
                particle_wall: false,
            }),
            "swapped-all" => Ok(Self::SwappedFriction {
                particle_wall: true,
            }),
            other => Err(SandfishError::invalid(
                "calibrate.friction_reading",
                other,
                "printed, swapped-pp or swapped-all",
            )),
        }
    }

    /// Refuses a reading that gives no physical factors (a negative or non-finite K factor).
    pub fn check(&self) -> Result<()> {
        match *self {
            Self::SurfaceEnergyScaled(k) if !(k.is_finite() && k >= 0.0) => Err(
                SandfishError::invalid("calibrate.surface_energy_factor", k, "finite and >= 0"),
            ),
            _ => Ok(()),
        }
    }

    /// The factors as this reading interprets them.
    pub fn apply(&self, mut f: ReposeFactors) -> ReposeFactors {
        match *self {
            Self::AsPrinted => {}
            Self::SwappedFriction { particle_wall } => {
                std::mem::swap(&mut f.static_friction_pp, &mut f.rolling_friction_pp);
                if particle_wall {
                    std::mem::swap(&mut f.static_friction_pw, &mut f.rolling_friction_pw);
                }
            }
            Self::SurfaceEnergyScaled(k) => f.surface_energy_j_m2 *= k,
        }
        f
    }
}

/// `factors` under every reading of `readings`, in order.
pub fn read_factors(readings: &[DesignReading], factors: ReposeFactors) -> ReposeFactors {
    readings.iter().fold(factors, |f, reading| reading.apply(f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readings_change_only_their_own_columns() {
        let printed = ReposeFactors::table9();
        let scaled = DesignReading::SurfaceEnergyScaled(0.5).apply(printed);
        assert_eq!(
            scaled.surface_energy_j_m2,
            0.5 * printed.surface_energy_j_m2
        );
        assert_eq!(
            ReposeFactors {
                surface_energy_j_m2: printed.surface_energy_j_m2,
                ..scaled
            },
            printed
        );
        assert_eq!(DesignReading::AsPrinted.apply(printed), printed);
        let both = read_factors(
            &[
                DesignReading::SwappedFriction {
                    particle_wall: true,
                },
                DesignReading::SwappedFriction {
                    particle_wall: true,
                },
            ],
            printed,
        );
        assert_eq!(both, printed, "exchanging twice is the printed reading");
        assert!(
            DesignReading::SurfaceEnergyScaled(f64::NAN)
                .check()
                .is_err()
        );
        assert!(DesignReading::SurfaceEnergyScaled(0.0).check().is_ok());
    }
}
