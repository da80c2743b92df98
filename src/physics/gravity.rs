//! Gravity (manual §3.15, "Gravity (planar and radial)"): an external body
//! force, the same on every particle that is free to move.
//!
//! The manual names the physics but gives no command; sphc's (documented in
//! docs/input-language.md and docs/physics.md):
//!
//! * `gravity GX [GY [GZ]]` — a uniform acceleration g (cm/s²), planar
//!   gravity: a = g, potential φ = −g·x;
//! * `gravity radial GM [X [Y [Z]]]` — a point mass GM (cm³/s²) at c
//!   (default the origin): a = −GM (x − c)/|x − c|³, φ = −GM/|x − c|
//!   (at the centre itself a = 0 and φ = 0: a particle there feels no pull
//!   by symmetry and contributes no potential energy, so nothing is infinite).
//!
//! The acceleration is added to the hydro's for every free particle; a
//! frozen particle (§2.10) keeps its velocity, and the work its constraint
//! does against gravity is counted with the rest of its work, so Echeck
//! (which includes the potential energy Σ m φ, `PE` in the history) stays
//! meaningful. A deck without `gravity` has `None`: nothing is computed.

use crate::particles::Vec3;

/// An external gravitational field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gravity {
    /// Uniform acceleration g, cm/s².
    Uniform(Vec3),
    /// Point mass GM (cm³/s²) at `centre`.
    Radial { gm: f64, centre: Vec3 },
}

impl Gravity {
    /// The acceleration at x, cm/s².
    pub fn accel(&self, x: &Vec3) -> Vec3 {
        match *self {
            Gravity::Uniform(g) => g,
            Gravity::Radial { gm, centre } => {
                let d = x - centre;
                let r2 = d.norm_squared();
                if r2 > 0.0 {
                    -gm * d / (r2 * r2.sqrt())
                } else {
                    Vec3::zeros()
                }
            }
        }
    }

    /// The potential at x, erg/g (a = −∇φ).
    pub fn potential(&self, x: &Vec3) -> f64 {
        match *self {
            Gravity::Uniform(g) => -g.dot(x),
            Gravity::Radial { gm, centre } => {
                let r = (x - centre).norm();
                if r > 0.0 {
                    -gm / r
                } else {
                    0.0
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative accuracy of a central difference of φ against a: the step
    /// is 1e-4 of the radius, so the truncation is ~1e-8 relative.
    const GRAD_TOL: f64 = 1e-6;

    #[test]
    fn the_acceleration_is_minus_the_gradient_of_the_potential() {
        let fields = [
            Gravity::Uniform(Vec3::new(1.0, -980.0, 3.0)),
            Gravity::Radial {
                gm: 3.986e20,
                centre: Vec3::new(1.0, 2.0, -1.0),
            },
        ];
        let x = Vec3::new(3.0, -4.0, 5.0);
        for g in fields {
            let a = g.accel(&x);
            let step = 1e-4 * (x - Vec3::new(1.0, 2.0, -1.0)).norm();
            for k in 0..3 {
                let mut xp = x;
                let mut xm = x;
                xp[k] += step;
                xm[k] -= step;
                let grad = (g.potential(&xp) - g.potential(&xm)) / (2.0 * step);
                assert!(
                    (a[k] + grad).abs() <= GRAD_TOL * a.norm(),
                    "{g:?}: a[{k}] = {}, -dphi = {}",
                    a[k],
                    -grad
                );
            }
        }
    }

    #[test]
    fn a_point_mass_pulls_inward_with_the_inverse_square_and_nothing_at_its_centre() {
        let g = Gravity::Radial {
            gm: 2.0,
            centre: Vec3::zeros(),
        };
        let a = g.accel(&Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(a, Vec3::new(-0.5, 0.0, 0.0));
        assert_eq!(g.accel(&Vec3::zeros()), Vec3::zeros());
        assert_eq!(g.potential(&Vec3::zeros()), 0.0);
    }
}
