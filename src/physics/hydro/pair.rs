//! Pair physics as small pure functions (manual §1.3, eqs 2–5 and 7).
//!
//! The force loop builds the pair geometry once ([`PairGeom`]: dx = x_i − x_j,
//! r, the pair smoothing length h̄ = (h_i + h_j)/2 and ∇_i W); these
//! functions return the pair's contribution to particle i. Because the kernel
//! is evaluated with h̄, ∇_j W_ji = −∇_i W_ij and the two one-sided calls of a
//! pair give equal and opposite momentum and an energy exchange that cancels:
//! the symmetric form [`hydro_pair_sym`] is two one-sided calls, and a test
//! checks it against the conservation laws.
//!
//! Symbols (MANUAL-NOTES.md):
//! * momentum, classic (4):   dv_i/dt = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j² + Π_ij) ∇_i W_ij
//! * momentum, `alt_pressure_term` (5): dv_i/dt = −Σ_j m_j ((P_i + P_j)/(ρ_i ρ_j) + Π_ij) ∇_i W_ij
//! * energy (7): de_i/dt = Σ_j m_j P_i/ρ_i² v_ij·∇_i W_ij + ½ Σ_j m_j Π_ij v_ij·∇_i W_ij
//!   (with the alt form the first term is m_j P_i/(ρ_i ρ_j) v_ij·∇_i W_ij, which is
//!   what conserves energy exactly with eq. 5)
//! * continuity (3): dρ_i/dt = Σ_j m_j v_ij·∇_i W_ij
//! * Monaghan viscosity (ref. 2): for v_ij·x_ij < 0,
//!   μ_ij = h̄ v_ij·x_ij / (r² + 0.01 h̄²),  Π_ij = (−α c̄ μ_ij + β μ_ij²)/ρ̄,
//!   bars being pair means; zero otherwise. With `balsara` Π is scaled by the
//!   pair mean of the switch f = |∇·v| / (|∇·v| + |∇×v| + 1e-4 c/h).

use crate::particles::Vec3;
use crate::physics::neighbours::{GradBatch, BATCH};
pub use crate::physics::PairGeom;

/// What one particle brings to a pair interaction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    pub m: f64,
    pub rho: f64,
    pub p: f64,
    pub cs: f64,
    pub v: Vec3,
    /// Balsara factor (1 when the switch is off).
    pub balsara: f64,
    /// P/ρ², the side's pressure coefficient of eq. (4), formed once per
    /// entry instead of once per pair (the same division, so the same bits).
    pub pr: f64,
}

impl Side {
    pub fn new(m: f64, rho: f64, p: f64, cs: f64, v: Vec3, balsara: f64) -> Side {
        Side {
            m,
            rho,
            p,
            cs,
            v,
            balsara,
            pr: p / (rho * rho),
        }
    }
}

/// Artificial-viscosity and formulation switches for the pair functions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairParams {
    pub av_alpha: f64,
    pub av_beta: f64,
    pub alt_pressure: bool,
}

/// The pair's contribution to particle i.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairTerms {
    /// Contribution to dv_i/dt.
    pub dv: Vec3,
    /// Contribution to de_i/dt.
    pub de: f64,
    /// m_j v_ij·∇_i W_ij: the continuity-equation term, also −ρ_i ∇·v_i's share.
    pub drho: f64,
    /// |μ_ij| (a compression rate × h; the viscous signal speed for dt_hy).
    pub mu: f64,
    /// Π_ij ρ̄ / c̄²: the dimensionless viscosity strength printed as `visc`.
    pub visc: f64,
}

/// Monaghan's Π_ij and μ_ij for a pair (zero when the pair separates).
#[inline(always)]
pub fn viscosity(a: &Side, b: &Side, g: &PairGeom, pp: &PairParams) -> (f64, f64) {
    let vdotx = (a.v - b.v).dot(&g.dx);
    if vdotx >= 0.0 {
        return (0.0, 0.0);
    }
    let mu = g.h * vdotx / (g.r * g.r + 0.01 * g.h * g.h);
    let c = 0.5 * (a.cs + b.cs);
    let rho = 0.5 * (a.rho + b.rho);
    let f = 0.5 * (a.balsara + b.balsara);
    let pi = f * (-pp.av_alpha * c * mu + pp.av_beta * mu * mu) / rho;
    (pi, mu)
}

/// The pressure coefficients of the pair's two sides: P_a/ρ_a², P_b/ρ_b²
/// (eq. 4), or P_a/(ρ_a ρ_b), P_b/(ρ_a ρ_b) with `alt_pressure_term` (eq. 5).
#[inline(always)]
pub fn pressure_coefficients(a: &Side, b: &Side, pp: &PairParams) -> (f64, f64) {
    if pp.alt_pressure {
        let q = 1.0 / (a.rho * b.rho);
        (a.p * q, b.p * q)
    } else {
        (a.pr, b.pr)
    }
}

/// Π_ij ρ̄ / c̄²: the dimensionless viscosity strength printed as `visc`.
#[inline]
pub fn visc_strength(a: &Side, b: &Side, pi: f64) -> f64 {
    let c = 0.5 * (a.cs + b.cs);
    let rho = 0.5 * (a.rho + b.rho);
    if c > 0.0 {
        pi * rho / (c * c)
    } else {
        0.0
    }
}

/// The pair's terms for particle `a` interacting with `b`. Inlined into the
/// fused loop, so a particle's sums stay in registers. A separating pair
/// (Π = 0) has no viscosity strength to divide out: `visc_strength` would
/// give ±0 there, which no maximum (started at +0) ever takes.
#[inline(always)]
pub fn hydro_pair(a: &Side, b: &Side, g: &PairGeom, pp: &PairParams) -> PairTerms {
    let (pi, mu) = viscosity(a, b, g, pp);
    let vdotg = (a.v - b.v).dot(&g.grad);
    let (pa, pb) = pressure_coefficients(a, b, pp);
    PairTerms {
        dv: -b.m * (pa + pb + pi) * g.grad,
        de: b.m * (pa + 0.5 * pi) * vdotg,
        drho: b.m * vdotg,
        mu: mu.abs(),
        visc: if pi == 0.0 {
            0.0
        } else {
            visc_strength(a, b, pi)
        },
    }
}

/// The sides of a batch's pairs field by field, gathered once per batch so
/// that [`hydro_batch`] reads contiguous arrays.
#[derive(Clone, Copy, Default)]
pub struct SideBatch {
    pub m: [f64; BATCH],
    pub rho: [f64; BATCH],
    pub p: [f64; BATCH],
    pub pr: [f64; BATCH],
    pub cs: [f64; BATCH],
    pub vx: [f64; BATCH],
    pub vy: [f64; BATCH],
    pub vz: [f64; BATCH],
    pub balsara: [f64; BATCH],
}

impl SideBatch {
    /// The sides of the pairs of `g` into the first slots, `side(j)` being
    /// entry j's.
    #[inline(always)]
    pub fn gather<'s>(&mut self, g: &GradBatch, side: impl Fn(usize) -> &'s Side) {
        let b = self;
        for q in 0..g.len() {
            let s = side(g.j[q] as usize);
            b.m[q] = s.m;
            b.rho[q] = s.rho;
            b.p[q] = s.p;
            b.pr[q] = s.pr;
            b.cs[q] = s.cs;
            b.vx[q] = s.v.x;
            b.vy[q] = s.v.y;
            b.vz[q] = s.v.z;
            b.balsara[q] = s.balsara;
        }
    }
}

/// The terms of a batch's pairs field by field ([`PairTerms`] of each).
#[derive(Clone, Copy, Default)]
pub struct TermBatch {
    pub dvx: [f64; BATCH],
    pub dvy: [f64; BATCH],
    pub dvz: [f64; BATCH],
    pub de: [f64; BATCH],
    pub drho: [f64; BATCH],
    pub mu: [f64; BATCH],
    pub visc: [f64; BATCH],
}

impl TermBatch {
    /// Pair `q`'s terms.
    #[inline(always)]
    pub fn get(&self, q: usize) -> PairTerms {
        PairTerms {
            dv: Vec3::new(self.dvx[q], self.dvy[q], self.dvz[q]),
            de: self.de[q],
            drho: self.drho[q],
            mu: self.mu[q],
            visc: self.visc[q],
        }
    }
}

/// [`hydro_pair`] for every pair of a batch, into the first slots of `t`:
/// particle `a` with the sides `b` over the geometry `g`. The same operations in the same order as
/// [`hydro_pair`], so the same bits, but in one loop without branches that
/// the compiler vectorises: the viscosity is computed for every pair and
/// kept for the approaching ones (a branch on approach is mispredicted
/// about half the time), the pressure form is fixed for the whole loop.
#[inline(always)]
pub fn hydro_batch(a: &Side, b: &SideBatch, g: &GradBatch, pp: &PairParams, t: &mut TermBatch) {
    if pp.alt_pressure {
        batch_terms::<true>(a, b, g, pp, t)
    } else {
        batch_terms::<false>(a, b, g, pp, t)
    }
}

/// [`hydro_batch`] with the pressure form fixed at compile time.
#[inline(always)]
fn batch_terms<const ALT: bool>(
    a: &Side,
    b: &SideBatch,
    g: &GradBatch,
    pp: &PairParams,
    t: &mut TermBatch,
) {
    for q in 0..g.len() {
        let (dx, dy, dz, s) = (g.dx[q], g.dy[q], g.dz[q], g.scale[q]);
        // ∇W = dx · scale, v_ab = v_a − v_b, the dot products as
        // `Vector3::dot` forms them: (x x' + y y') + z z'
        let (gx, gy, gz) = (dx * s, dy * s, dz * s);
        let (ux, uy, uz) = (a.v.x - b.vx[q], a.v.y - b.vy[q], a.v.z - b.vz[q]);
        let vdotx = ux * dx + uy * dy + uz * dz;
        let vdotg = ux * gx + uy * gy + uz * gz;
        // viscosity (as `viscosity`), kept only on approach
        let (h, r) = (g.h[q], g.r[q]);
        let mu_c = h * vdotx / (r * r + 0.01 * h * h);
        let c = 0.5 * (a.cs + b.cs[q]);
        let rho = 0.5 * (a.rho + b.rho[q]);
        let f = 0.5 * (a.balsara + b.balsara[q]);
        let pi_c = f * (-pp.av_alpha * c * mu_c + pp.av_beta * mu_c * mu_c) / rho;
        let separating = vdotx >= 0.0;
        let pi = if separating { 0.0 } else { pi_c };
        let mu = if separating { 0.0 } else { mu_c };
        // pressure coefficients (as `pressure_coefficients`)
        let (pa, pb) = if ALT {
            let k = 1.0 / (a.rho * b.rho[q]);
            (a.p * k, b.p[q] * k)
        } else {
            (a.pr, b.pr[q])
        };
        let m = b.m[q];
        let fv = -m * (pa + pb + pi);
        t.dvx[q] = fv * gx;
        t.dvy[q] = fv * gy;
        t.dvz[q] = fv * gz;
        t.de[q] = m * (pa + 0.5 * pi) * vdotg;
        t.drho[q] = m * vdotg;
        t.mu[q] = mu.abs();
        // visc_strength, zero where Π is
        let vs = if c > 0.0 { pi * rho / (c * c) } else { 0.0 };
        t.visc[q] = if pi == 0.0 { 0.0 } else { vs };
    }
}

/// Both sides of a pair at once: (terms for a, terms for b).
#[inline]
pub fn hydro_pair_sym(a: &Side, b: &Side, g: &PairGeom, pp: &PairParams) -> (PairTerms, PairTerms) {
    (hydro_pair(a, b, g, pp), hydro_pair(b, a, &g.reversed(), pp))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Round-off allowance for sums of a handful of products.
    const ROUNDOFF: f64 = 1e-12;

    /// Two unequal sides and a pair geometry (the other pair tests' too).
    pub(crate) fn sides() -> (Side, Side, PairGeom) {
        let a = Side::new(0.3, 2.0, 5.0, 3.0, Vec3::new(1.0, -0.5, 0.2), 0.7);
        let b = Side::new(0.7, 1.1, 1.5, 1.2, Vec3::new(-0.4, 0.3, 0.0), 0.9);
        let dx = Vec3::new(0.3, 0.1, -0.2);
        let r = dx.norm();
        let g = PairGeom {
            dx,
            r,
            h: 0.5,
            grad: -2.0 * dx / r,
        };
        (a, b, g)
    }

    fn check_conservation(pp: PairParams) {
        let (a, b, g) = sides();
        let (ta, tb) = hydro_pair_sym(&a, &b, &g, &pp);
        // momentum: m_a dv_a + m_b dv_b = 0
        let dp = a.m * ta.dv + b.m * tb.dv;
        assert!(dp.norm() < ROUNDOFF * (a.m * ta.dv.norm()), "momentum {dp}");
        // angular momentum: the pair force is central
        let torque = g.dx.cross(&(a.m * ta.dv));
        assert!(torque.norm() < ROUNDOFF * g.r * a.m * ta.dv.norm());
        // energy: Σ m (v·dv + de) = 0
        let de = a.m * (a.v.dot(&ta.dv) + ta.de) + b.m * (b.v.dot(&tb.dv) + tb.de);
        let scale = a.m * ta.de.abs() + b.m * tb.de.abs();
        assert!(de.abs() < ROUNDOFF * scale, "energy {de} vs {scale}");
        // the continuity term is symmetric
        assert!((ta.drho / b.m - tb.drho / a.m).abs() < ROUNDOFF * ta.drho.abs() / b.m);
    }

    #[test]
    fn symmetric_form_conserves_momentum_and_energy() {
        check_conservation(PairParams {
            av_alpha: 1.0,
            av_beta: 1.0,
            alt_pressure: false,
        });
        check_conservation(PairParams {
            av_alpha: 1.0,
            av_beta: 1.0,
            alt_pressure: true,
        });
        check_conservation(PairParams {
            av_alpha: 0.0,
            av_beta: 0.0,
            alt_pressure: false,
        });
    }

    #[test]
    fn symmetric_form_is_two_one_sided_calls() {
        let (a, b, g) = sides();
        let pp = PairParams {
            av_alpha: 1.0,
            av_beta: 2.0,
            alt_pressure: false,
        };
        let (ta, tb) = hydro_pair_sym(&a, &b, &g, &pp);
        assert_eq!(ta, hydro_pair(&a, &b, &g, &pp));
        assert_eq!(tb, hydro_pair(&b, &a, &g.reversed(), &pp));
    }

    /// A batch of pairs with i's side `a`: neighbours approaching and
    /// separating, with and without sound speed or viscosity factor.
    fn batch_of(a: &Side) -> (Vec<Side>, GradBatch) {
        let mut sides = Vec::new();
        let mut g = GradBatch::default();
        for q in 0..BATCH - 3 {
            let t = q as f64;
            let v = Vec3::new((0.7 * t).sin(), (1.3 * t).cos(), 0.1 * t - 1.0);
            let cs = if q % 7 == 3 { 0.0 } else { 1.0 + 0.1 * t };
            let balsara = if q % 5 == 2 { 0.0 } else { 0.5 + 0.01 * t };
            sides.push(Side::new(
                0.5 + 0.01 * t,
                1.0 + 0.05 * t,
                2.0 - 0.03 * t,
                cs,
                v,
                balsara,
            ));
            let dx = Vec3::new((0.3 * t).cos(), (0.9 * t).sin(), 0.2 - 0.01 * t) * 0.4;
            let r = dx.norm();
            g.j[q] = q as u32;
            (g.dx[q], g.dy[q], g.dz[q]) = (dx.x, dx.y, dx.z);
            g.r[q] = r;
            g.h[q] = 0.3 + 0.01 * t;
            g.scale[q] = -(1.0 + t) / r;
        }
        // a neighbour at rest relative to a: v_ab = 0, no viscosity
        sides[4].v = a.v;
        g.n = BATCH - 3;
        (sides, g)
    }

    #[test]
    fn batch_terms_are_the_pair_terms_bit_for_bit() {
        let (a, _, _) = sides();
        let (bs, g) = batch_of(&a);
        let mut b = SideBatch::default();
        b.gather(&g, |j| &bs[j]);
        let mut approaching = 0;
        for (alpha, beta, alt) in [(1.0, 2.0, false), (1.0, 2.0, true), (0.0, 0.0, false)] {
            let pp = PairParams {
                av_alpha: alpha,
                av_beta: beta,
                alt_pressure: alt,
            };
            let mut t = TermBatch::default();
            hydro_batch(&a, &b, &g, &pp, &mut t);
            // compiled for AVX2 (where the CPU has it), the same bits
            let mut tw = TermBatch::default();
            crate::physics::neighbours::wide(
                #[inline(always)]
                || hydro_batch(&a, &b, &g, &pp, &mut tw),
            );
            for (q, bq) in bs.iter().enumerate().take(g.len()) {
                let want = hydro_pair(&a, bq, &g.geom(q), &pp);
                let got = t.get(q);
                let bits = |x: &PairTerms| {
                    [x.dv.x, x.dv.y, x.dv.z, x.de, x.drho, x.mu, x.visc].map(f64::to_bits)
                };
                assert_eq!(bits(&got), bits(&want), "pair {q} {pp:?}");
                assert_eq!(bits(&tw.get(q)), bits(&want), "AVX2, pair {q} {pp:?}");
                approaching += usize::from(want.visc > 0.0);
            }
        }
        // both kinds of pair are in the batch
        assert!(approaching > 0 && approaching < 2 * g.len());
    }

    #[test]
    fn viscosity_acts_only_on_approach() {
        let (a, mut b, g) = sides();
        let pp = PairParams {
            av_alpha: 1.0,
            av_beta: 1.0,
            alt_pressure: false,
        };
        // a moves towards b (v_ab · x_ab < 0 for this geometry)
        assert!((a.v - b.v).dot(&g.dx) > 0.0);
        assert_eq!(viscosity(&a, &b, &g, &pp), (0.0, 0.0));
        b.v = a.v + g.dx; // now v_ab = −dx: approaching
        let (pi, mu) = viscosity(&a, &b, &g, &pp);
        assert!(pi > 0.0 && mu < 0.0);
        let expect_mu = g.h * (-g.r * g.r) / (g.r * g.r + 0.01 * g.h * g.h);
        assert!((mu - expect_mu).abs() < ROUNDOFF * expect_mu.abs());
    }
}
