//! The rates of the particles due at a substep of individual time steps
//! (`time_steps = individual`, src/sim/block.rs): the phases of
//! [`super::evaluate`] — ghosts, tree and lists, density, EOS, the hydro
//! pair loop, assemble — with the density sum, the pair loop and assemble
//! for the due particles only. A neighbour that is not due brings its
//! predicted state: the caller's drifted positions and predicted v, e, h,
//! and its predicted density (docs/physics.md, "Individual time steps").
//!
//! With every particle due the rates, derived fields and step limits are
//! those of [`super::evaluate`], bit for bit (tests/suite/block_steps.rs):
//! the same terms in the same order, over every particle's lists with the
//! skin ([`Lists`]'s `full`, reused while within it).
//!
//! A substep with some particles due costs what those particles need
//! (docs/performance.md, "Individual time steps"): the tree of the last
//! substep refitted to the moved particles ([`crate::tree::Tree::refit`];
//! rebuilt when a leaf has grown by [`TREE_SLACK`]), the due particles'
//! lists in exact reach (used at that substep only, so without a skin),
//! and the predicted density and the EOS of the particles their sums read
//! only (the due ones and their neighbours). Every sum still filters by the
//! exact pair rule in index order, so the rates do not depend on which
//! lists were used.
//!
//! Gas only: the families and options that config.rs refuses with
//! `time_steps = individual` are not composed here.

use rayon::prelude::*;

use crate::kernel::{Kernel, KernelChoice};
use crate::parallel::Split;
use crate::particles::{Derived, Evolved, Vec3};
use crate::timers::{Phase as T, Timers};
use crate::tree::{neighbour_lists_masked, NeighbourList, Tree};

use super::family::Family;
use super::hydro::pair::Side;
use super::{
    equation_of_state, family, neighbours, pair_ctx, Consts, Neighbourhood, PhysicsConfig,
    PhysicsError, Scratch, StageDiag, MIN_CHUNK, SKIN,
};

/// A refitted tree is built afresh when a leaf's box has grown by more than
/// this many of its largest h since the build: past that the queries near
/// it scan a shell of candidates as thick again as their reach. On the
/// full-sphere 3D Sedov blast (docs/performance.md) the tree is built at 3
/// of 201 substeps at 1/dx = 32 and at 6 of 411 at 1/dx = 56.
pub const TREE_SLACK: f64 = 1.0;

/// The neighbourhoods of the block steps' evaluations and what they keep
/// from one substep to the next.
#[derive(Debug, Default)]
pub struct Lists {
    /// Every particle's lists with the skin: the evaluations of every
    /// particle ([`neighbours::build`], reused while within the skin).
    full: Scratch,
    /// The due particles' lists of the last substep, in exact reach.
    due: Scratch,
    /// The tree over `due`'s entries, refitted from substep to substep.
    tree: Option<Tree>,
    /// The ghosts' sources when the tree was built: other ghosts are built
    /// afresh (a refit of other entries would hold, but loosely).
    tree_src: Vec<u32>,
    /// The last evaluation used `full`.
    last_full: bool,
    /// The substeps' density and EOS fields of every particle; only those
    /// of the particles the due sums read are current.
    derived: Derived,
    /// The substeps' hydro sides of every entry; only those of the
    /// entries the due sums read are current.
    sides: Vec<Side>,
    /// Scratch flags of the particles (all false between uses).
    flag: Vec<bool>,
    /// Tree builds and refits of the substeps (diagnostics).
    pub tree_builds: u64,
    pub refits: u64,
}

impl Lists {
    /// The neighbourhood of the last evaluation.
    pub fn neighbourhood<'a>(&'a self, n: usize, kernel: &'a KernelChoice) -> Neighbourhood<'a> {
        let sc = if self.last_full {
            &self.full
        } else {
            &self.due
        };
        Neighbourhood::of(sc, n, kernel)
    }

    /// Ghosts, the tree (refitted, or built when it cannot be or has grown
    /// too loose) and the lists of the particles `due` of state `s`.
    fn build_due(&mut self, cfg: &PhysicsConfig, s: &Evolved, due: &[u32], timers: &mut Timers) {
        timers.start(T::BuildTree);
        let n = s.len();
        let sc = &mut self.due;
        cfg.boundaries
            .make_ghosts(&s.x, &s.v, &s.h, SKIN, &mut sc.ghosts);
        sc.pos.clear();
        sc.pos.extend_from_slice(&s.x);
        sc.pos.extend_from_slice(&sc.ghosts.x);
        sc.h.clear();
        sc.h.extend_from_slice(&s.h);
        sc.h.extend_from_slice(&sc.ghosts.h);
        let refitted = match &mut self.tree {
            Some(tree) if tree.len() == sc.pos.len() && self.tree_src == sc.ghosts.src => {
                tree.refit(&sc.pos, &sc.h) <= TREE_SLACK
            }
            _ => false,
        };
        if refitted {
            self.refits += 1;
        } else {
            self.tree = Some(Tree::build(&sc.pos, &sc.h, cfg.dim()));
            self.tree_src.clone_from(&sc.ghosts.src);
            self.tree_builds += 1;
        }
        let tree = self.tree.as_ref().expect("the tree was just made");
        self.flag.resize(n, false);
        for &i in due {
            self.flag[i as usize] = true;
        }
        // the old lists go first, so old and new never coexist in memory
        sc.nl = NeighbourList::default();
        sc.nl = neighbour_lists_masked(tree, &sc.pos, &sc.h, &self.flag, cfg.kernel.support());
        for &i in due {
            self.flag[i as usize] = false;
        }
        sc.share = Some(Split::even(n));
        self.last_full = false;
    }

    /// The particles the sums of the particles `due` read (themselves and
    /// the sources of their neighbours in reach), in increasing order.
    fn read_by(&mut self, n: usize, kernel: &KernelChoice, due: &[u32]) -> Vec<u32> {
        let nb = Neighbourhood::of(&self.due, n, kernel);
        let flag = &mut self.flag;
        let mut read: Vec<u32> = Vec::with_capacity(4 * due.len());
        let mut note = |q: usize| {
            if !flag[q] {
                flag[q] = true;
                read.push(q as u32);
            }
        };
        for &i in due {
            note(i as usize);
            nb.for_each_pair(i as usize, |j, _, _| note(nb.source(j)));
        }
        for &q in &read {
            flag[q as usize] = false;
        }
        read.sort_unstable();
        read
    }
}

/// What the evaluation of the due particles gives.
#[derive(Debug, Clone, Default)]
pub struct Due {
    /// With every particle due: every particle's EOS fields, `art_visc`,
    /// `rhodelv` and `a`. Empty at a substep with some particles due.
    pub derived: Derived,
    /// The step limits and the viscosity over the due particles (as
    /// `assemble` finds them over all).
    pub diag: StageDiag,
    /// Per due particle k (particle `due[k]`): its summed density, dv/dt,
    /// de/dt, dh/dt, the continuity rate dρ/dt (Σ m_j v_ij·∇W, what
    /// predicts its density while it is not due), and its own physics step
    /// min(h/(c + μ_max), the families' limit, sqrt(h/|a|)).
    pub rho: Vec<f64>,
    pub dv: Vec<Vec3>,
    pub de: Vec<f64>,
    pub dh: Vec<f64>,
    pub drho: Vec<f64>,
    pub dt: Vec<f64>,
}

/// Evaluate the particles `due` (indices in increasing order) of state `s`
/// at time `t`; a particle that is not due brings `rho_pred(i)` as its
/// density (asked only of the particles the due sums read).
#[allow(clippy::too_many_arguments)]
pub fn evaluate_due(
    cfg: &PhysicsConfig,
    c: Consts,
    t: f64,
    s: &Evolved,
    rho_pred: impl Fn(usize) -> f64 + Sync,
    due: &[u32],
    lists: &mut Lists,
    timers: &mut Timers,
) -> Result<Due, PhysicsError> {
    debug_assert!(!cfg.continuity && !cfg.geometry.is_cylindrical() && cfg.xsph.is_none());
    let n = s.len();
    let all = due.len() == n;
    if all {
        neighbours::build(
            &cfg.boundaries,
            &cfg.kernel,
            cfg.dim(),
            s,
            &mut lists.full,
            timers,
        );
        lists.last_full = true;
    } else {
        lists.build_due(cfg, s, due, timers);
    }
    // the particles whose density and EOS fields the sums read
    let read = if all {
        Vec::new()
    } else {
        lists.read_by(n, &cfg.kernel, due)
    };
    timers.start(T::Density);
    let sums: Vec<f64> = {
        let nb = lists.neighbourhood(n, &cfg.kernel);
        let ghost_masses: Vec<f64>;
        let entries = if nb.ghosts.is_empty() {
            c.m
        } else {
            ghost_masses = (0..nb.len()).map(|j| c.m[nb.source(j)]).collect();
            &ghost_masses
        };
        due.par_iter()
            .with_min_len(MIN_CHUNK)
            .map(|&i| {
                let r = nb.density_sum(i as usize, entries);
                // quiet start (§2.6), as `density` scales the sum
                if c.r0.is_empty() {
                    r
                } else {
                    r * c.r0[i as usize]
                }
            })
            .collect()
    };
    let bad_rho = |i: usize, r: f64| PhysicsError::BadValue {
        pnum: c.pnum[i],
        what: "density",
        value: r,
        t,
    };
    let d = if all {
        if let Some((i, &r)) = sums
            .iter()
            .enumerate()
            .find(|(_, r)| !(**r > 0.0 && r.is_finite()))
        {
            return Err(bad_rho(i, r));
        }
        timers.start(T::Eos);
        equation_of_state(cfg, c, t, s, sums.clone())?
    } else {
        let mut d = std::mem::take(&mut lists.derived);
        for v in [&mut d.rho, &mut d.p, &mut d.t, &mut d.cs, &mut d.eos_hist] {
            v.resize(n, 0.0);
        }
        d.phase.resize(n, 0);
        for &i in &read {
            d.rho[i as usize] = rho_pred(i as usize);
        }
        for (&i, &r) in due.iter().zip(&sums) {
            d.rho[i as usize] = r;
        }
        if let Some(&i) = read
            .iter()
            .find(|&&i| !(d.rho[i as usize] > 0.0 && d.rho[i as usize].is_finite()))
        {
            return Err(bad_rho(i as usize, d.rho[i as usize]));
        }
        timers.start(T::Eos);
        eos_of(cfg, c, t, s, &read, &mut d)?;
        d
    };
    timers.start(T::Hydro);
    let rows = if all {
        let ctx = pair_ctx(cfg, c, s, &d, &lists.full);
        family::force_pass_of(&cfg.hydro, &ctx, &cfg.hydro.sides(&ctx), due)
    } else {
        // the sides of the entries the due sums read: the particles `read`
        // and the ghosts (whose sources are among them when they are read)
        let ctx = pair_ctx(cfg, c, s, &d, &lists.due);
        let entries = ctx.nb.len();
        let sides = &mut lists.sides;
        sides.resize(entries, Side::new(0.0, 1.0, 0.0, 0.0, Vec3::zeros(), 1.0));
        cfg.hydro.sides_of(&ctx, &read, sides);
        let ghosts: Vec<u32> = (n as u32..entries as u32).collect();
        cfg.hydro.sides_of(&ctx, &ghosts, sides);
        family::force_pass_of(&cfg.hydro, &ctx, sides, due)
    };
    timers.start(T::Compute);
    let mut out = Due {
        diag: StageDiag::none(),
        dv: Vec::with_capacity(due.len()),
        de: Vec::with_capacity(due.len()),
        dh: Vec::with_capacity(due.len()),
        drho: Vec::with_capacity(due.len()),
        dt: Vec::with_capacity(due.len()),
        ..Default::default()
    };
    let diag = &mut out.diag;
    // the limits in index order with assemble's rules (ties keep the
    // earlier particle), so an all-due evaluation finds assemble's
    for (&i, o) in due.iter().zip(&rows) {
        let i = i as usize;
        let dt_hy = (s.h[i] / (d.cs[i] + o.mu_max)).min(o.dt);
        diag.note_hydro(dt_hy, i);
        let an = o.dv.norm();
        let dt_fl = if an > 0.0 {
            (s.h[i] / an).sqrt()
        } else {
            f64::INFINITY
        };
        diag.note_flow(dt_fl, i);
        diag.note_visc(o.visc, i, o.visc_j);
        out.dv.push(o.dv);
        out.de.push(o.de);
        out.dh.push(o.dh);
        out.drho.push(o.drho);
        out.dt.push(dt_hy.min(dt_fl));
    }
    out.rho = sums;
    if all {
        let mut d = d;
        d.art_visc = rows.iter().map(|o| o.visc).collect();
        d.rhodelv = rows.iter().map(|o| -o.drho).collect();
        d.a = rows.iter().map(|o| o.dv).collect();
        out.derived = d;
    } else {
        lists.derived = d;
    }
    timers.stop();
    Ok(out)
}

/// The EOS fields of the particles `read` of `d` (their densities set),
/// as [`equation_of_state`] gives them, checked likewise.
fn eos_of(
    cfg: &PhysicsConfig,
    c: Consts,
    t: f64,
    s: &Evolved,
    read: &[u32],
    d: &mut Derived,
) -> Result<(), PhysicsError> {
    debug_assert!(!cfg.eos_only_quiet || c.r0.is_empty());
    let thermo: Vec<_> = read
        .par_iter()
        .with_min_len(MIN_CHUNK)
        .map(|&i| {
            let i = i as usize;
            cfg.region_eos[c.region[i] as usize].from_rho_e(d.rho[i], s.e[i], c.hist[i])
        })
        .collect();
    for (&i, th) in read.iter().zip(thermo) {
        let i = i as usize;
        if !(th.p.is_finite() && th.cs > 0.0 && th.cs.is_finite()) {
            let (what, value) = if th.p.is_finite() {
                ("sound speed", th.cs)
            } else {
                ("pressure", th.p)
            };
            return Err(PhysicsError::BadValue {
                pnum: c.pnum[i],
                what,
                value,
                t,
            });
        }
        d.p[i] = th.p;
        d.t[i] = th.t;
        d.cs[i] = th.cs;
        d.phase[i] = th.phase.code();
        d.eos_hist[i] = th.hist;
    }
    Ok(())
}
