//! The particle store: structure of arrays, with the evolved, derived and
//! per-particle constant state kept apart (as SWIFT's part/xpart).
//!
//! * [`Evolved`] is what the Runge–Kutta stepper integrates: position,
//!   velocity, specific internal energy, smoothing length and (only with
//!   `continuity = true`) density. The stepper sees nothing else.
//! * [`Particles`] holds the evolved state plus the constants of each particle
//!   (mass, region, material, number) and the derived fields the equation of
//!   state and the force loop fill in (pressure, temperature, sound speed,
//!   phase, and diagnostics).
//!
//! Vectors are always `Vector3<f64>`; in 1D and 2D the unused components stay
//! exactly zero, so one code path serves every dimension.

use nalgebra::Vector3;

pub type Vec3 = Vector3<f64>;

/// The state the stepper integrates. Every field has one entry per real
/// particle. `rho` is empty unless the density is integrated by continuity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Evolved {
    pub x: Vec<Vec3>,
    pub v: Vec<Vec3>,
    pub e: Vec<f64>,
    pub h: Vec<f64>,
    pub rho: Vec<f64>,
}

/// Time derivatives of [`Evolved`], same layout.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rates {
    pub dx: Vec<Vec3>,
    pub dv: Vec<Vec3>,
    pub de: Vec<f64>,
    pub dh: Vec<f64>,
    pub drho: Vec<f64>,
}

impl Evolved {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

impl Rates {
    pub fn zeros(n: usize, with_rho: bool) -> Self {
        Rates {
            dx: vec![Vec3::zeros(); n],
            dv: vec![Vec3::zeros(); n],
            de: vec![0.0; n],
            dh: vec![0.0; n],
            drho: if with_rho { vec![0.0; n] } else { Vec::new() },
        }
    }
}

/// Everything the code knows about the particles.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Particles {
    /// Evolved state (integrated by the stepper).
    pub s: Evolved,

    // --- constants of each particle, set at setup ---
    /// Mass, g.
    pub m: Vec<f64>,
    /// Region index (0-based; printed 1-based as in SPHC).
    pub region: Vec<u32>,
    /// Material index into the problem's material table.
    pub material: Vec<u32>,
    /// Particle number, unique for the life of the run (1-based).
    pub pnum: Vec<u64>,

    // --- derived fields, recomputed from the evolved state ---
    /// Density, g/cc (sum of masses, or a copy of `s.rho` with continuity).
    pub rho: Vec<f64>,
    /// Pressure, dyn/cm².
    pub p: Vec<f64>,
    /// Temperature, K.
    pub t: Vec<f64>,
    /// Sound speed, cm/s.
    pub cs: Vec<f64>,
    /// Phase code of §3.5 (SOLID 0, LIQUID 10, ...).
    pub phase: Vec<i32>,
    /// Per-particle EOS history variable (porosity for crush-type EOSs; 0 otherwise).
    pub eos_hist: Vec<f64>,
    /// Quiet-start density correction ρ_setup/ρ_sum(t = 0) (§2.6); 1 where none.
    pub r0: Vec<f64>,

    // --- diagnostics from the last force evaluation (dump_eos / dump_accel) ---
    /// Largest artificial-viscosity Π_ij·ρ̄/c̄² ... see physics::hydro; dimensionless.
    pub art_visc: Vec<f64>,
    /// ρ ∇·v, g/cc/s.
    pub rhodelv: Vec<f64>,
    /// Acceleration, cm/s².
    pub a: Vec<Vec3>,
}

impl Particles {
    /// Number of real particles.
    pub fn len(&self) -> usize {
        self.m.len()
    }
    pub fn is_empty(&self) -> bool {
        self.m.is_empty()
    }

    /// An empty store with room for `capacity` particles (nparticles).
    pub fn with_capacity(capacity: usize) -> Self {
        let mut p = Particles::default();
        p.reserve(capacity);
        p
    }

    pub fn reserve(&mut self, n: usize) {
        self.s.x.reserve(n);
        self.s.v.reserve(n);
        self.s.e.reserve(n);
        self.s.h.reserve(n);
        self.m.reserve(n);
        self.region.reserve(n);
        self.material.reserve(n);
        self.pnum.reserve(n);
        self.rho.reserve(n);
        self.t.reserve(n);
    }

    /// Append one particle made by the setup. Derived fields are zeroed;
    /// the run's initialisation fills them.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        x: Vec3,
        v: Vec3,
        m: f64,
        h: f64,
        rho: f64,
        t: f64,
        region: u32,
        material: u32,
    ) {
        self.s.x.push(x);
        self.s.v.push(v);
        self.s.e.push(0.0);
        self.s.h.push(h);
        self.m.push(m);
        self.region.push(region);
        self.material.push(material);
        self.pnum.push(self.pnum.len() as u64 + 1);
        self.rho.push(rho);
        self.t.push(t);
        self.p.push(0.0);
        self.cs.push(0.0);
        self.phase.push(0);
        self.eos_hist.push(0.0);
        self.r0.push(1.0);
        self.art_visc.push(0.0);
        self.rhodelv.push(0.0);
        self.a.push(Vec3::zeros());
    }

    /// Total mass, g.
    pub fn total_mass(&self) -> f64 {
        self.m.iter().sum()
    }
}
