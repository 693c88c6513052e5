//! Manathara et al.'s θ-based ETA (paper eqs 17–21), kept to show where it disagrees with the
//! Dubins longest path (the paper's Figure 5).

use super::{angle_of, dubins_longest_path, normalize_angle, turning_center};
use super::{GeometryError, Pose, Turn};
use nalgebra::Point2;
use std::f64::consts::{PI, TAU};

/// Manathara et al.'s θ-based ETA (paper eqs 17–21), for showing where it disagrees with the DLP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManatharaEta {
    /// θ1 (eq. 17), radians.
    pub theta1: f64,
    /// θ2 = π/2 − α (eq. 18), radians, not normalised (as the formula gives it).
    pub theta2: f64,
    /// θ3 = arctan(Δy/Δx) (eq. 19), radians, principal branch (as the formula gives it).
    pub theta3: f64,
    /// θ2 and θ3 as counter-clockwise angles in `[0, 2π)` (what a drawing shows, paper Fig. 5).
    pub theta2_ccw: f64,
    pub theta3_ccw: f64,
    /// ETA path length `D · v` by eq. 20 (target on the right) or eq. 21 (on the left), metres.
    pub length: f64,
    /// The DLP length for the same pose, target and radius.
    pub dlp_length: f64,
}

impl ManatharaEta {
    /// `length − dlp_length`: positive where the θ formulas overestimate.
    pub fn discrepancy(&self) -> f64 {
        self.length - self.dlp_length
    }
}

/// Manathara's ETA as a path length (multiply by 1/v for time), evaluated as printed in the paper
/// with one reading made explicit: eq. 17 prints `acos(|target − centre| / r)`, which is
/// undefined for every target outside the circle (all of them, for the DLP); we use
/// `acos(r / |target − centre|)`, which reproduces the paper's Figure 5 value θ1 = 67.92°.
/// Everything else — θ3 by the plain arctangent, θ2 = π/2 − α un-normalised, and the straight
/// part `r·tan θ2` — is kept as printed, since those are what the paper's Figure 5 criticises.
pub fn manathara_eta(
    pose: &Pose,
    target: &Point2<f64>,
    radius: f64,
) -> Result<ManatharaEta, GeometryError> {
    let dlp = dubins_longest_path(pose, target, radius)?;
    let turn = match dlp.turn {
        Turn::Straight => Turn::Left,
        t => t,
    };
    let center = turning_center(pose, radius, turn);
    let w = target - center;
    let distance = w.norm();
    let theta1 = (radius / distance).clamp(-1.0, 1.0).acos();
    let theta2 = PI / 2.0 - pose.heading;
    let theta3 = (w.y / w.x).atan();
    let length = match turn {
        // eq. 20: target on the right
        Turn::Left => radius * (TAU - (theta1 - (theta2 - theta3))) + radius * theta2.tan(),
        // eq. 21: target on the left
        _ => radius * (TAU - (theta1 - (PI - theta3) - theta2)) + radius * theta2.tan(),
    };
    Ok(ManatharaEta {
        theta1,
        theta2,
        theta3,
        theta2_ccw: normalize_angle(theta2),
        theta3_ccw: angle_of(w),
        length,
        dlp_length: dlp.length,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn manathara_reproduces_the_figure_5_style_discrepancy() {
        // Heading 210°: θ2 = 90° − 210° = −120°, the paper's Figure 5 value.
        let pose = Pose::new(500.0, 500.0, 210f64.to_radians());
        let m = manathara_eta(&pose, &Point2::new(300.0, 300.0), 50.0).unwrap();
        assert!((m.theta2.to_degrees() + 120.0).abs() < 1e-9);
        assert!(m.theta2_ccw >= 0.0 && m.theta2_ccw < TAU);
        assert!(
            m.discrepancy().abs() > 1.0,
            "the θ formulas should disagree here"
        );
    }
}
