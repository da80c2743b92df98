//! The Sedov–Taylor point blast in a cold uniform γ-law gas, spherical:
//! the similarity solution (Sedov, *Similarity and Dimensional Methods in
//! Mechanics*, 1959, ch. IV; Taylor 1950), integrated here from the
//! strong-shock jump conditions inward; the truth of the full-sphere Sedov
//! deck of individual time steps (docs/validation.md).
//!
//! With R = ξ0 (E t²/ρ0)^(1/5), Ṙ = αR/t (α = 2/5) and η = r/R, the flow is
//! u = Ṙ φ(η), ρ = ρ0 ψ(η), p = ρ0 Ṙ² π(η); mass, momentum and entropy
//! conservation give
//! (φ − η) ψ' + ψ φ' + 2ψφ/η = 0,
//! (α − 1) φ + α (φ − η) φ' + α π'/ψ = 0,
//! 2(α − 1) π + α (φ − η) (π' − γ π ψ'/ψ) = 0,
//! from φ = 2/(γ + 1), ψ = (γ + 1)/(γ − 1), π = 2/(γ + 1) at the shock
//! (η = 1), solved for the derivatives and integrated by RK4. The energy
//! E = 4π ρ0 R³ Ṙ² ∫ η² (ψ φ²/2 + π/(γ − 1)) dη fixes ξ0 (1.1517 for
//! γ = 5/3: Kamm & Timmes, LA-UR-07-2849, 2007; tested below).

/// Integration steps in η from the shock to [`ETA_MIN`].
const STEPS: usize = 20_000;
/// Where the integration stops: the density there is below 1e-9 ρ0 for
/// γ ≥ 1.4 (ψ falls as a high power of η), so the profile is zero inside.
const ETA_MIN: f64 = 0.02;

/// The similarity profile of one γ.
#[derive(Debug, Clone)]
pub struct Sedov {
    pub gamma: f64,
    /// R = ξ0 (E t²/ρ0)^(1/5).
    pub xi0: f64,
    /// (η, ψ = ρ/ρ0) from the shock inward.
    profile: Vec<(f64, f64)>,
}

/// (φ', ψ', π') at η for the state (φ, ψ, π).
fn rates(g: f64, eta: f64, y: [f64; 3]) -> [f64; 3] {
    let a = 0.4;
    let [phi, psi, pi] = y;
    let d = phi - eta;
    let dpsi = ((1.0 - a) * phi + 2.0 * a * d * phi / eta - 2.0 * (1.0 - a) * pi / (psi * d))
        / (a / psi * (g * pi / psi - d * d));
    let dphi = -2.0 * phi / eta - d * dpsi / psi;
    let dpi = 2.0 * (1.0 - a) * pi / (a * d) + g * pi * dpsi / psi;
    [dphi, dpsi, dpi]
}

impl Sedov {
    pub fn new(gamma: f64) -> Sedov {
        let g = gamma;
        let mut y = [2.0 / (g + 1.0), (g + 1.0) / (g - 1.0), 2.0 / (g + 1.0)];
        let step = -(1.0 - ETA_MIN) / STEPS as f64;
        let mut eta = 1.0;
        let f = |eta: f64, y: [f64; 3]| eta * eta * (0.5 * y[1] * y[0] * y[0] + y[2] / (g - 1.0));
        let mut integral = 0.0;
        let mut profile = vec![(eta, y[1])];
        let add =
            |y: [f64; 3], k: [f64; 3], s: f64| [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]];
        for _ in 0..STEPS {
            let k1 = rates(g, eta, y);
            let k2 = rates(g, eta + 0.5 * step, add(y, k1, 0.5 * step));
            let k3 = rates(g, eta + 0.5 * step, add(y, k2, 0.5 * step));
            let k4 = rates(g, eta + step, add(y, k3, step));
            let next = [
                y[0] + step / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                y[1] + step / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
                y[2] + step / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
            ];
            // the trapezoid rule on the energy integrand (its error is far
            // below the profile's at this step)
            integral += -step * 0.5 * (f(eta, y) + f(eta + step, next));
            eta += step;
            y = next;
            profile.push((eta, y[1].max(0.0)));
        }
        let xi0 = (1.0 / (4.0 * std::f64::consts::PI * 0.16 * integral)).powf(0.2);
        Sedov {
            gamma,
            xi0,
            profile,
        }
    }

    /// The shock radius at time t for blast energy e in gas of density rho0.
    pub fn radius(&self, e: f64, rho0: f64, t: f64) -> f64 {
        self.xi0 * (e * t * t / rho0).powf(0.2)
    }

    /// The density at radius r (linear between the profile's points; ρ0
    /// outside the shock, 0 inside [`ETA_MIN`]).
    pub fn density(&self, e: f64, rho0: f64, t: f64, r: f64) -> f64 {
        let eta = r / self.radius(e, rho0, t);
        if eta > 1.0 {
            return rho0;
        }
        if eta < ETA_MIN {
            return 0.0;
        }
        // the profile runs from η = 1 down in equal steps
        let h = (1.0 - ETA_MIN) / STEPS as f64;
        let k = (((1.0 - eta) / h) as usize).min(STEPS - 1);
        let (e0, p0) = self.profile[k];
        let (e1, p1) = self.profile[k + 1];
        rho0 * (p0 + (p1 - p0) * (eta - e0) / (e1 - e0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ξ0 for γ = 5/3 (Kamm & Timmes 2007, Table 2's α = 0.4936 gives
    /// ξ0 = α^(−1/5) = 1.1517) and γ = 1.4 (1.0328, their Table 2, α = 0.8510)
    /// to the tables' four digits.
    const XI0_REL: f64 = 2e-4;

    #[test]
    fn xi0_matches_the_published_values() {
        for (g, alpha) in [(5.0 / 3.0, 0.4936f64), (1.4, 0.8510)] {
            let s = Sedov::new(g);
            let want = alpha.powf(-0.2);
            assert!(
                (s.xi0 / want - 1.0).abs() < XI0_REL,
                "gamma {g}: xi0 {} against {want}",
                s.xi0
            );
        }
    }

    #[test]
    fn density_is_the_jump_at_the_shock_and_mass_is_conserved() {
        let s = Sedov::new(5.0 / 3.0);
        let r = s.radius(1.0, 1.0, 1.0);
        assert!((s.density(1.0, 1.0, 1.0, r * (1.0 - 1e-9)) - 4.0).abs() < 1e-6);
        assert_eq!(s.density(1.0, 1.0, 1.0, r * 1.01), 1.0);
        // the swept mass is all inside the shock: ∫ 4π r² ρ dr = 4/3 π R³ ρ0
        let n = 20_000;
        let m: f64 = (0..n)
            .map(|k| {
                let x = (k as f64 + 0.5) / n as f64 * r;
                4.0 * std::f64::consts::PI * x * x * s.density(1.0, 1.0, 1.0, x) * r / n as f64
            })
            .sum();
        let want = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        assert!((m / want - 1.0).abs() < 1e-3, "mass {m} against {want}");
    }
}
