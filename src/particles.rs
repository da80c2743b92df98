//! The particle store: structure of arrays, declared once in the field
//! registry below (see `fields.rs` for what the declaration generates).
//!
//! * [`Evolved`] is what the Runge–Kutta stepper integrates: position,
//!   velocity, specific internal energy, smoothing length and (only in the
//!   `continuity` group) density. The stepper sees nothing else.
//! * [`Particles`] holds the evolved state plus the constants of each particle
//!   (mass, region, material, number), the fields each evaluation derives
//!   (pressure, temperature, sound speed, phase), the path-dependent state
//!   (EOS history, committed per accepted step; quiet-start r0) and the
//!   diagnostics of the last evaluation.
//! * [`Derived`] is what one evaluation produces; [`Particles::commit`] makes
//!   it current and says whether committed path-dependent state changed.
//!
//! Vectors are always `Vec3`; in 1D and 2D the unused components stay
//! exactly zero, so one code path serves every dimension.
//!
//! To add a field: one line in the right group below (type, default, unit,
//! its dump columns with their file positions); everything that lists fields
//! follows from it. An optional group is a block under `optional`, turned on
//! with `groups.NAME` (or `Store::enable_group`).

use nalgebra::Vector3;

use crate::fields::{col, DimRule::All, DimRule::AtLeast, Group::*, Sym3, EXACT_INT};

pub type Vec3 = Vector3<f64>;

/// |x|, scaled so that huge coordinates do not overflow.
fn radius(x: &Vec3) -> f64 {
    let big = x.amax();
    if big == 0.0 {
        0.0
    } else {
        big * (x / big).norm()
    }
}

crate::particle_store! {
    store Particles; evolved Evolved; rates Rates; derived Derived; groups Groups;
    evolved {
        /// Position, cm.
        x: Vec3, rate dx, "cm", present |_: &Particles| true, opt None,
            err |y, i, _c, dt, d| dt * d.norm() / y.h[i],
            cols [0 => col(0, "x", Base, All).plot(), 1 => col(1, "y", Base, AtLeast(2)).plot(),
                  2 => col(2, "z", Base, AtLeast(3)).plot()];
        /// Velocity, cm/s.
        v: Vec3, rate dv, "cm/s", present |_: &Particles| true, opt None,
            err |y, i, c, dt, d| dt * d.norm() / (y.v[i].norm() + c),
            cols [0 => col(3, "vx", Base, All), 1 => col(4, "vy", Base, AtLeast(2)),
                  2 => col(5, "vz", Base, AtLeast(3))];
        /// Specific internal energy, erg/g (the manual's "ergs"); its error is
        /// measured against the particle's internal plus kinetic energy,
        /// floored at 1% of c².
        e: f64, rate de, "erg/g", present |_: &Particles| true, opt None,
            err |y, i, c, dt, d| (dt * d).abs()
                / (y.e[i].abs() + 0.5 * y.v[i].norm_squared() + 1e-2 * c * c),
            cols [0 => col(8, "energy", Base, All)];
        /// Smoothing length, cm.
        h: f64, rate dh, "cm", present |_: &Particles| true, opt None,
            err |y, i, _c, dt, d| (dt * d).abs() / y.h[i],
            cols [0 => col(9, "h", Base, All)];
        /// Density integrated by the continuity equation, g/cc (`continuity = true`).
        rho: f64, rate drho, "g/cm^3", present |p: &Particles| p.groups.continuity, opt Some("continuity"),
            err |y, i, _c, dt, d| (dt * d).abs() / y.rho[i],
            cols [0 => col(26, "rho_evolved", Restart, All)];
        /// Work the constraint of a frozen particle (§2.10) has done on the
        /// rest of the problem, erg: its rate is −m(v·a + de/dt) with the
        /// acceleration and heating the hydro gave it and the constraint
        /// withheld, so Echeck can count what a piston puts in. Integrated
        /// like the state; it does not steer the step (error term 0).
        work: f64, rate dwork, "erg", present |p: &Particles| p.groups.mobility, opt Some("mobility"),
            err |_y, _i, _c, _dt, _d| 0.0,
            cols [0 => col(33, "work", Restart, All)];
        /// Per-particle viscosity coefficient α of the time-dependent
        /// switch (`visc_switch = true`; Morris & Monaghan 1997). A
        /// numerical switch, not a solution variable: no term of the step
        /// error (it is clamped to [α_min, av_alpha] where it is used).
        alpha: f64, rate dalpha, "1", present |p: &Particles| p.groups.visc_switch, opt Some("visc_switch"),
            err |_y, _i, _c, _dt, _d| 0.0,
            cols [0 => col(40, "visc_alpha", Restart, All)];
        /// Total specific energy e + v²/2, erg/g (`total_energy = true`):
        /// integrated with rate de/dt + v·dv/dt; e is set to etot − v²/2
        /// after every stage. Its error is e's (no term of its own).
        etot: f64, rate detot, "erg/g", present |p: &Particles| p.groups.total_energy, opt Some("total_energy"),
            err |_y, _i, _c, _dt, _d| 0.0,
            cols [0 => col(60, "etot", Restart, All)];
        /// Deviatoric stress S of the tensor strength form (`strength_form =
        /// tensor`, physics/solid/), dyn/cm², Voigt order (xx, yy, zz, xy,
        /// xz, yz); in 2D plane strain S_zz is the out-of-plane deviator, in
        /// RZ (x = r, y = z) the third component is S_θθ. No term of the
        /// step error: the stress follows the velocity field, whose error
        /// the step controls (and the return after each stage bounds it).
        stress_dev: Sym3, rate dstress_dev, "dyn/cm^2", present |p: &Particles| p.groups.tensor, opt Some("tensor"),
            err |_y, _i, _c, _dt, _d| 0.0,
            cols [0 => col(70, "sxx", Base, All), 1 => col(71, "syy", Base, All),
                  2 => col(72, "szz", Base, All), 3 => col(73, "sxy", Base, AtLeast(2)),
                  4 => col(74, "sxz", Base, AtLeast(3)), 5 => col(75, "syz", Base, AtLeast(3))];
        /// Equivalent plastic strain ε̄ of the tensor form, changed only by
        /// the von Mises return after each stage (rate 0, no error term).
        eps_bar: f64, rate deps_bar, "1", present |p: &Particles| p.groups.tensor, opt Some("tensor"),
            err |_y, _i, _c, _dt, _d| 0.0,
            cols [0 => col(76, "eps_bar", Base, All)];
    }
    constant {
        /// Mass, g.
        m: f64 = 0.0, "g", cols [0 => col(12, "mass", Base, All)];
        /// Region index (0-based; 1-based in files, as in SPHC).
        region: u32 = 0, "1",
            cols [0 => col(13, "region", Base, All).plot().int(1, u32::MAX as i64 + 1).offset(1.0)];
        /// Material index into the problem's material table.
        material: u32 = 0, "1", cols [0 => col(23, "material", Restart, All).int(0, u32::MAX as i64)];
        /// Particle number, unique for the life of the run (1-based).
        pnum: u64 = 0, "1", cols [0 => col(14, "pnum", Base, All).int(0, EXACT_INT)];
    }
    derived {
        /// Density, g/cc (sum of masses, or a copy of `s.rho` with continuity).
        rho: f64 = 0.0, "g/cm^3", cols [0 => col(6, "density", Base, All).plot()];
        /// Pressure, dyn/cm².
        p: f64 = 0.0, "dyn/cm^2", cols [0 => col(10, "pressure", Base, All)];
        /// Temperature, K (the setup's temperature until the first evaluation).
        t: f64 = 0.0, "K", cols [0 => col(7, "temp", Base, All)];
        /// Sound speed, cm/s.
        cs: f64 = 0.0, "cm/s", cols [];
        /// Phase code of §3.5 (SOLID 0, LIQUID 10, ...).
        phase: i32 = 0, "1",
            cols [0 => col(11, "phase", Base, All).plot().int(i32::MIN as i64, i32::MAX as i64)];
    }
    trial {
        /// EOS history variable (porosity of the crush family; 0 otherwise):
        /// proposed by every evaluation, committed when a step is accepted.
        eos_hist: f64 = 0.0, "1", cols [0 => col(24, "eos_hist", Restart, All)];
    }
    history {
        /// Quiet-start density correction ρ_setup/ρ_sum(t = 0) (§2.6); 1 where none.
        r0: f64 = 1.0, "1", cols [0 => col(25, "r0", Restart, All)];
    }
    diagnostic {
        /// Largest artificial viscosity Π_ij ρ̄/c̄² over the particle's pairs; dimensionless.
        art_visc: f64 = 0.0, "1", cols [0 => col(15, "art_visc", Eos, All)];
        /// ρ ∇·v, g/cc/s.
        rhodelv: f64 = 0.0, "g/cm^3/s", cols [0 => col(16, "rhodelv", Eos, All)];
        /// Acceleration, cm/s².
        a: Vec3 = Vec3::zeros(), "cm/s^2",
            cols [0 => col(17, "ax", Accel, All), 1 => col(18, "ay", Accel, AtLeast(2)),
                  2 => col(19, "az", Accel, AtLeast(3))];
    }
    optional {
        continuity {}
        // Strength diagnostics (§3.7–3.8), recomputed from the committed
        // state when a dump is written (a strength run).
        strength {
            /// Largest |deviatoric pair strain| over the particle's bonds.
            eps: f64 = 0.0, "1", cols [0 => col(27, "eps", Base, All)];
            /// Largest |pair stress| over its bonds, dyn/cm².
            stress: f64 = 0.0, "dyn/cm^2", cols [0 => col(28, "stress", Base, All)];
            /// Mean |plastic pair strain| over its bonds (§3.8).
            eps_yield: f64 = 0.0, "1", cols [0 => col(29, "eps_yield", Base, All)];
        }
        // `strain_rate` on (§3.9): the mean relative yield increase of its bonds.
        jc_rate {
            strain_rate: f64 = 0.0, "1", cols [0 => col(30, "strain_rate", Base, All)];
        }
        // `temp_soft` on (§3.10): the softening factor 1 − T*^m.
        jc_temp {
            temp_var: f64 = 1.0, "1", cols [0 => col(31, "temp_var", Base, All)];
        }
        visc_switch {}
        total_energy {}
        // `strength_form = tensor` (physics/solid/): the evolved deviatoric
        // stress and equivalent plastic strain
        tensor {}
        // Quiet start with strength (§2.6): the correction decays with the
        // particle's plastic distortion (`events::decay_quiet`); a run with
        // a yielding strength law and quiet-start particles.
        quiet_decay {
            /// The quiet-start correction at setup, ρ_setup/ρ_sum(t = 0);
            /// 1 once released (melted or vaporized).
            r0_setup: f64 = 1.0, "1", cols [0 => col(47, "r0_setup", Restart, All)];
            /// Running maximum of the particle's plastic distortion: the
            /// largest |plastic pair strain| ε_p of its intact bonds at any
            /// accepted step; never decreases.
            qs_strain: f64 = 0.0, "1", cols [0 => col(48, "qs_strain", Restart, All)];
        }
        // `fracture` on (§3.11): recomputed from the bonds when a dump is written.
        fracture {
            /// Number of the particle's bonds that are broken (§3.11 `nfrac`).
            nfrac: u32 = 0, "1", cols [0 => col(41, "nfrac", Base, All).int(0, u32::MAX as i64)];
        }
        // `weibull` / `weibull2` in some region (§3.12): drawn at setup, read back on restart.
        weibull {
            /// Weibull flaw factor 1 + X (§3.12; 1 in regions without flaws).
            weibull: f64 = 1.0, "1", cols [0 => col(42, "weibull", Base, All)];
        }
        // `particle_division = true` (§2.9): set at t = 0, inherited by the children.
        division {
            /// Smoothing length beyond which the particle divides, cm.
            h_trig: f64 = 0.0, "cm", cols [0 => col(45, "h_trig", Restart, All)];
            /// Divisions behind the particle (its generation).
            ndiv: u8 = 0, "1", cols [0 => col(46, "ndiv", Base, All).int(0, u8::MAX as i64)];
        }
        // strength with `cylindrical = true` (issue 12, physics/strength/rz.rs):
        // set at setup, read back on restart
        hoop {
            /// R̃₀, the ring's regularised radius at setup, cm (ε_θθ = ln(R̃/R̃₀)).
            r_axis0: f64 = 0.0, "cm", cols [0 => col(50, "r_axis0", Restart, All)];
            /// ε_p,θ, the ring's plastic hoop strain (committed when a step is accepted).
            eps_p_hoop: f64 = 0.0, "1", cols [0 => col(51, "eps_p_hoop", Restart, All)];
        }
        mobility {
            /// Mobility code: [`FREE`] (0), [`FROZEN`] (1) while frozen
            /// (§2.10): density and pressure computed, no acceleration and
            /// no heating applied, so its velocity stays; the boundary
            /// zones' buffer particles (§2.7) [`INFLOW`] (2) and
            /// [`OUTFLOW`] (3) are held the same way, and the wall layers
            /// [`FIXED`] (4, state held) and [`GLUED`] (5, position held,
            /// energy evolving) at rest.
            frozen: u8 = 0, "1", cols [0 => col(32, "frozen", Restart, All).int(0, GLUED as i64)];
        }
    }
    computed {
        "cm", col(20, "r", Rad, All), |p: &Particles, i: usize| radius(&p.s.x[i]);
        // Angle about the origin measured from the line x = 0 (the +y axis) toward +x.
        "rad", col(21, "theta", Rad, All), |p: &Particles, i: usize| p.s.x[i].x.atan2(p.s.x[i].y);
        "cm/s", col(22, "vr", Rad, All), |p: &Particles, i: usize| {
            let r = radius(&p.s.x[i]);
            if r > 0.0 {
                p.s.v[i].dot(&(p.s.x[i] / r))
            } else {
                0.0
            }
        };
    }
    attached {
        /// Persistent nearest-neighbour bonds and their per-bond state (a
        /// strength run; `.nbr` files beside its dumps), following the
        /// particles when they are reordered or removed.
        bonds: Option<crate::bonds::BondStore>;
    }
}

impl Particles {
    /// Append one particle made by the setup (the remaining fields at their
    /// defaults; the run's initialisation fills them). Its number is the next.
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
        let i = self.len();
        self.push_default();
        self.s.x[i] = x;
        self.s.v[i] = v;
        self.s.h[i] = h;
        self.m[i] = m;
        self.region[i] = region;
        self.material[i] = material;
        self.pnum[i] = i as u64 + 1;
        self.rho[i] = rho;
        self.t[i] = t;
    }

    /// Total mass, g: the exact sum, rounded once (`parallel::sum`), as
    /// the history's TM (`state::Totals`), so the two agree bit for bit.
    pub fn total_mass(&self) -> f64 {
        let mut s = crate::parallel::sum::ExactSum::new();
        self.m.iter().for_each(|&m| s.add(m));
        s.value()
    }

    /// Turn the continuity group on (density evolved, starting from `rho`)
    /// or off.
    pub fn set_continuity(&mut self, on: bool) {
        self.groups.continuity = on;
        if on {
            self.s.rho.clone_from(&self.rho);
        } else {
            self.s.rho.clear();
        }
    }
}

/// Mobility codes of the `frozen` field: a free particle.
pub const FREE: u8 = 0;
/// A particle of a frozen region (§2.10), freed at its defrost time.
pub const FROZEN: u8 = 1;
/// A buffer particle of an inflow zone (§2.7, `boundary::inflow`).
pub const INFLOW: u8 = 2;
/// A buffer particle of an outflow zone (§2.7, `boundary::outflow`).
pub const OUTFLOW: u8 = 3;
/// A particle of a `fixed` wall layer (§2.7, `boundary::wall_layer`).
pub const FIXED: u8 = 4;
/// A particle of a `glued` wall layer: its energy evolves.
pub const GLUED: u8 = 5;

impl Particles {
    /// Turn the total-energy group on (etot = e + v²/2 of the current
    /// state) or off.
    pub fn set_total_energy(&mut self, on: bool) {
        self.groups.total_energy = on;
        self.s.etot = if on {
            (0..self.len())
                .map(|i| self.s.e[i] + 0.5 * self.s.v[i].norm_squared())
                .collect()
        } else {
            Vec::new()
        };
    }

    /// Turn the tensor strength form's group on (S = 0 and ε̄ = 0 where the
    /// store has none yet) or off.
    pub fn set_tensor(&mut self, on: bool) {
        self.groups.tensor = on;
        if on {
            if self.s.stress_dev.len() != self.len() {
                self.s.stress_dev = vec![Sym3::zeros(); self.len()];
                self.s.eps_bar = vec![0.0; self.len()];
            }
        } else {
            self.s.stress_dev.clear();
            self.s.eps_bar.clear();
        }
    }

    /// Turn the viscosity-switch group on (α starting at `alpha0` where the
    /// store has none yet) or off.
    pub fn set_visc_switch(&mut self, on: bool, alpha0: f64) {
        self.groups.visc_switch = on;
        if on {
            if self.s.alpha.len() != self.len() {
                self.s.alpha = vec![alpha0; self.len()];
            }
        } else {
            self.s.alpha.clear();
        }
    }

    /// Per-particle mobility (§2.10): on when any region is frozen
    /// (`region_frozen[r]` is its defrost time, infinite for never; `None`
    /// for a region that is not frozen). A defrost time of 0 or less leaves
    /// the region free from the start. The constraint work starts at 0.
    /// `zones`: the run has inflow or outflow buffers (on even if nothing
    /// is frozen).
    pub fn set_mobility(&mut self, region_frozen: &[Option<f64>], zones: bool) {
        let on = zones || region_frozen.iter().any(|f| f.is_some());
        self.groups.mobility = on;
        if !on {
            self.frozen.clear();
            self.s.work.clear();
            return;
        }
        self.frozen = self
            .region
            .iter()
            .map(|&r| u8::from(region_frozen[r as usize].is_some_and(|t| t > 0.0)))
            .collect();
        self.s.work = vec![0.0; self.len()];
    }

    /// Free the frozen particles of every region whose defrost time has come
    /// (t ≥ its time, to one part in 1e12). True if any was freed.
    pub fn defrost(&mut self, region_frozen: &[Option<f64>], t: f64) -> bool {
        let mut changed = false;
        for i in 0..self.frozen.len() {
            if self.frozen[i] == FROZEN {
                if let Some(at) = region_frozen[self.region[i] as usize] {
                    if t >= at * (1.0 - 1e-12) {
                        self.frozen[i] = 0;
                        changed = true;
                    }
                }
            }
        }
        changed
    }
}
