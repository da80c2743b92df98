//! Fracture per bond (manual §3.11), Weibull flaws (§3.12) and the
//! fragments a fractured body is made of (issue 11): pure functions, so the
//! strength family (`mod.rs`) and the output only loop around them.
//!
//! # Fracture (§3.11)
//! "The fracture criterion on the strain is applied separately to each
//! particle (i, j) connection": a bond breaks when its elongation
//! (r − r0)/r0 exceeds the maximum elongation Em of its law (the material's
//! `em`, the mean of the two materials' between regions), in tension only —
//! a compressed bond never breaks ([`bond_breaks`]). A broken bond stays
//! broken (the bond field `broken`, commit rule monotone) and carries no
//! deviatoric force ("Deviatoric strength is set to zero on any connection
//! flagged as FRACTURED"); the pressure, from the EOS, still acts. The
//! elongation is the bond's own, r/r0 − 1, the engineering strain of the
//! tensile test Em comes from (not the deviatoric pair strain s − βθ).
//!
//! # Weibull flaws (§3.12)
//! Each particle of a `weibull` / `weibull2` region draws a flaw factor
//! f = 1 + X, X ≥ 0 Weibull-distributed with scale `width` w and shape k:
//! P(X ≤ x) = 1 − exp(−(x/w)^k) ([`weibull_cdf`]). The manual gives no
//! formula, only that X is "the factor added to the usual fracture
//! criterion", that its mode moves from X = 0 (shape 1) toward X = w = 1
//! (shape 4) as the shape grows, and that width 0.2 is "approximately
//! centred" at 1.2; the Weibull law with scale w has exactly these
//! properties (mode w((k−1)/k)^{1/k}, 0 for k = 1 and 0.93 w for k = 4; mean
//! wΓ(1 + 1/k), 0.89 w for k = 2). `weibull` multiplies Em by f, `weibull2`
//! multiplies Sy and St (and the Johnson–Cook A and B) by f. A bond takes
//! the smaller factor of its two ends (the weakest flaw decides, §3.12);
//! particles of regions without the option have f = 1.
//!
//! The draw is counter-based: X of particle `pnum` is the inverse CDF of a
//! uniform number made by hashing (seed, pnum) with SplitMix64
//! ([`uniform`]), so it depends on nothing else — not on the thread count,
//! the particle order or the bond set — and a restart reads the factors
//! back from the dump column `weibull`.
//!
//! # Fragments
//! A fragment is a set of particles connected by unbroken bonds
//! ([`fragment_labels`]: union-find over the bonds in canonical order,
//! the smaller root kept, so the result depends only on the bond set and
//! the flags). Particles of a fluid phase (liquid or vapour) belong to no
//! fragment: they are one class of their own. [`fragments`] sums mass,
//! centre of mass, momentum and phase per fragment in particle order and
//! sorts the fragments by mass (largest first), ties by their lowest pnum.

use crate::particles::Vec3;

use super::model::{FlowLaw, JcParams};

/// True when a bond of reference length `r0`, now `r` long, exceeds the
/// maximum elongation `em` in tension: (r − r0)/r0 > em. Never in
/// compression (r ≤ r0), whatever `em`.
#[inline]
pub fn bond_breaks(r: f64, r0: f64, em: f64) -> bool {
    r > r0 && (r - r0) > em * r0
}

/// Which strength constant a region's flaws scale (§3.12).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlawKind {
    /// `weibull`: the fracture strain Em.
    Strain,
    /// `weibull2`: the yield and tensile strengths Sy, St.
    Strength,
}

/// A region's `weibull` / `weibull2` option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weibull {
    pub kind: FlawKind,
    /// Scale w of X (default 1).
    pub width: f64,
    /// Shape k of X (default 2).
    pub shape: f64,
}

/// Defaults of `weibull [width [shape]]` (§3.12).
pub const WEIBULL_WIDTH: f64 = 1.0;
pub const WEIBULL_SHAPE: f64 = 2.0;

impl Weibull {
    /// From the option's 0, 1 or 2 numbers.
    pub fn from_args(kind: FlawKind, args: &[f64]) -> Weibull {
        Weibull {
            kind,
            width: args.first().copied().unwrap_or(WEIBULL_WIDTH),
            shape: args.get(1).copied().unwrap_or(WEIBULL_SHAPE),
        }
    }
}

/// Stream constant of the flaw draw, so that the flaws do not repeat the
/// setup perturbation's numbers for the same seed.
const FLAW_STREAM: u64 = 0x5765_6962_756c_6c21; // "Weibull!"

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijection of u64
/// whose outputs pass BigCrush for consecutive inputs.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform number in (0, 1) (never 0 or 1) from (seed, pnum): 53 bits of
/// the hash, offset by half a unit.
pub fn uniform(seed: i64, pnum: u64) -> f64 {
    let a = mix64((seed as u64) ^ FLAW_STREAM);
    let b = mix64(a ^ pnum.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    ((b >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// X = w (−ln(1 − u))^{1/k}: the inverse of [`weibull_cdf`].
pub fn weibull_x(u: f64, width: f64, shape: f64) -> f64 {
    width * (-(-u).ln_1p()).powf(1.0 / shape)
}

/// P(X ≤ x) = 1 − exp(−(x/w)^k) for x ≥ 0.
pub fn weibull_cdf(x: f64, width: f64, shape: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else if width <= 0.0 {
        1.0
    } else {
        -(-(x / width).powf(shape)).exp_m1()
    }
}

/// The probability density of X, (k/w)(x/w)^{k−1} exp(−(x/w)^k) (the
/// curves of the §3.12 figure).
pub fn weibull_pdf(x: f64, width: f64, shape: f64) -> f64 {
    if x < 0.0 || width <= 0.0 {
        return 0.0;
    }
    let z = x / width;
    shape / width * z.powf(shape - 1.0) * (-z.powf(shape)).exp()
}

/// The flaw factor f = 1 + X of particle `pnum` (≥ 1).
pub fn flaw_factor(seed: i64, pnum: u64, w: &Weibull) -> f64 {
    1.0 + weibull_x(uniform(seed, pnum), w.width, w.shape)
}

/// A flow law with its strengths multiplied by `f` (`weibull2`): Sy, St
/// and the Johnson–Cook A, B.
pub fn scale_strength(flow: &FlowLaw, f: f64) -> FlowLaw {
    FlowLaw {
        sy: flow.sy * f,
        st: flow.st * f,
        jc: flow.jc.map(|j| JcParams {
            a: j.a * f,
            b: j.b * f,
            n: j.n,
        }),
        ..*flow
    }
}

/// Label of a particle of a fluid phase (no fragment).
pub const FLUID: u32 = u32::MAX;

/// The root of `i` with path halving.
fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let g = parent[parent[i as usize] as usize];
        parent[i as usize] = g;
        i = g;
    }
    i
}

/// Component labels of `n` particles joined by the bonds `ends` (canonical
/// order) that are not `broken` (empty: none broken), fluid particles
/// excluded ([`FLUID`]). A label is the lowest particle index of its
/// component.
pub fn fragment_labels(n: usize, ends: &[[u32; 2]], broken: &[bool], fluid: &[bool]) -> Vec<u32> {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for (b, &[lo, hi]) in ends.iter().enumerate() {
        if broken.get(b).copied().unwrap_or(false) || fluid[lo as usize] || fluid[hi as usize] {
            continue;
        }
        let (a, c) = (find(&mut parent, lo), find(&mut parent, hi));
        if a != c {
            let (keep, drop) = (a.min(c), a.max(c));
            parent[drop as usize] = keep;
        }
    }
    (0..n as u32)
        .map(|i| {
            if fluid[i as usize] {
                FLUID
            } else {
                find(&mut parent, i)
            }
        })
        .collect()
}

/// One fragment (or the fluid class).
#[derive(Debug, Clone, PartialEq)]
pub struct Fragment {
    /// Number of particles.
    pub n: usize,
    /// Mass, g.
    pub mass: f64,
    /// Centre of mass, cm.
    pub com: Vec3,
    /// Velocity of the centre of mass, cm/s.
    pub v: Vec3,
    /// Mean phase code of its particles.
    pub phase: f64,
    /// Lowest particle number in it (the tie-break of the order).
    pub min_pnum: u64,
}

/// The particle data the fragment sums read.
#[derive(Clone, Copy)]
pub struct FragmentView<'a> {
    pub x: &'a [Vec3],
    pub v: &'a [Vec3],
    pub m: &'a [f64],
    pub phase: &'a [i32],
    pub pnum: &'a [u64],
}

/// The fragments of `labels` (from [`fragment_labels`]), largest mass
/// first (ties: lowest pnum first), and the fluid class (None when no
/// particle is fluid). Sums run in particle order: deterministic.
pub fn fragments(v: &FragmentView, labels: &[u32]) -> (Vec<Fragment>, Option<Fragment>) {
    let n = labels.len();
    let empty = || Fragment {
        n: 0,
        mass: 0.0,
        com: Vec3::zeros(),
        v: Vec3::zeros(),
        phase: 0.0,
        min_pnum: u64::MAX,
    };
    // slot of each root, in order of first appearance
    let mut slot = vec![u32::MAX; n];
    let mut out: Vec<Fragment> = Vec::new();
    let mut fluid: Option<Fragment> = None;
    for (i, &label) in labels.iter().enumerate() {
        let f = if label == FLUID {
            fluid.get_or_insert_with(empty)
        } else {
            let r = label as usize;
            if slot[r] == u32::MAX {
                slot[r] = out.len() as u32;
                out.push(empty());
            }
            &mut out[slot[r] as usize]
        };
        f.n += 1;
        f.mass += v.m[i];
        f.com += v.m[i] * v.x[i];
        f.v += v.m[i] * v.v[i];
        f.phase += v.phase[i] as f64;
        f.min_pnum = f.min_pnum.min(v.pnum[i]);
    }
    let finish = |f: &mut Fragment| {
        if f.mass > 0.0 {
            f.com /= f.mass;
            f.v /= f.mass;
        }
        f.phase /= f.n as f64;
    };
    out.iter_mut().for_each(finish);
    if let Some(f) = fluid.as_mut() {
        finish(f);
    }
    out.sort_by(|a, b| b.mass.total_cmp(&a.mass).then(a.min_pnum.cmp(&b.min_pnum)));
    (out, fluid)
}

/// The screen summary: number of fragments, largest mass, mass-weighted
/// mean speed Σ m|v| / Σ m over the fragments (their centre-of-mass speeds).
pub fn summary(frags: &[Fragment]) -> (usize, f64, f64) {
    let largest = frags.first().map_or(0.0, |f| f.mass);
    let (mut mv, mut m) = (0.0, 0.0);
    for f in frags {
        mv += f.mass * f.v.norm();
        m += f.mass;
    }
    (frags.len(), largest, if m > 0.0 { mv / m } else { 0.0 })
}

/// The fragments of a particle state, as [`fragments`] gives them: a
/// particle at or above the melting phase is fluid, and two particles are
/// joined by a bond that is not broken and whose ends are within the
/// kernel's reach, |x_i − x_j| < `support`·(h_i + h_j)/2. A bond stretched
/// beyond it still pulls (the pair force weighs by W′(r0)), but only in a
/// region without fracture can it get there unbroken (Em ≪ the stretch to
/// 2h̄); its ends are counted apart, as their SPH sums no longer see each
/// other.
pub fn of_state(
    v: &FragmentView,
    h: &[f64],
    support: f64,
    ends: &[[u32; 2]],
    broken: &[bool],
) -> (Vec<Fragment>, Option<Fragment>) {
    fragments(v, &labels_of_state(v, h, support, ends, broken))
}

/// The fragment labels [`of_state`] sums ([`fragment_labels`] with its
/// fluid phases and cut bonds).
pub fn labels_of_state(
    v: &FragmentView,
    h: &[f64],
    support: f64,
    ends: &[[u32; 2]],
    broken: &[bool],
) -> Vec<u32> {
    let melt = crate::eos::Phase::Melting.code();
    let fluid: Vec<bool> = v.phase.iter().map(|&ph| ph >= melt).collect();
    let cut: Vec<bool> = ends
        .iter()
        .enumerate()
        .map(|(b, &[i, j])| {
            let (i, j) = (i as usize, j as usize);
            broken.get(b).copied().unwrap_or(false)
                || (v.x[i] - v.x[j]).norm() >= support * 0.5 * (h[i] + h[j])
        })
        .collect();
    fragment_labels(v.m.len(), ends, &cut, &fluid)
}

/// The CDAT table `f.##` (docs/cdat.md): one row per fragment, largest
/// first, ids 1, 2, ...; the fluid class, if any, last with id 0. Columns
/// `id n mass x [y [z]] vx [vy [vz]] phase`.
pub fn table(
    frags: &[Fragment],
    fluid: Option<&Fragment>,
    dim: usize,
    meta: Vec<(String, crate::cdat::MetaValue)>,
) -> crate::cdat::Table {
    use crate::cdat::MetaValue;
    let axes = ["x", "y", "z"];
    let mut columns: Vec<String> = vec!["id".into(), "n".into(), "mass".into()];
    let mut units: Vec<String> = vec!["1".into(), "1".into(), "g".into()];
    for a in &axes[..dim] {
        columns.push(a.to_string());
        units.push("cm".into());
    }
    for a in &axes[..dim] {
        columns.push(format!("v{a}"));
        units.push("cm/s".into());
    }
    columns.push("phase".into());
    units.push("1".into());
    let rows: Vec<(f64, &Fragment)> = frags
        .iter()
        .enumerate()
        .map(|(k, f)| ((k + 1) as f64, f))
        .chain(fluid.map(|f| (0.0, f)))
        .collect();
    let mut data: Vec<Vec<f64>> = vec![Vec::with_capacity(rows.len()); columns.len()];
    for (id, f) in &rows {
        let mut c = 0;
        let mut put = |x: f64| {
            data[c].push(x);
            c += 1;
        };
        put(*id);
        put(f.n as f64);
        put(f.mass);
        for k in 0..dim {
            put(f.com[k]);
        }
        for k in 0..dim {
            put(f.v[k]);
        }
        put(f.phase);
    }
    let mut all = vec![
        ("code".to_string(), MetaValue::Str("sphc".into())),
        (
            "code_version".to_string(),
            MetaValue::Str(env!("CARGO_PKG_VERSION").into()),
        ),
        ("kind".to_string(), MetaValue::Str("fragments".into())),
        ("dimension".to_string(), MetaValue::Int(dim as i64)),
        ("fragments".to_string(), MetaValue::Int(frags.len() as i64)),
    ];
    all.extend(meta);
    crate::cdat::Table {
        meta: all,
        columns,
        units,
        rows: rows.len(),
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::strength::Share;

    /// A 1D elastic family of one region with fracture on, for two
    /// particles 1 mm apart (h = Δx).
    fn two_particles(r: f64) -> (super::super::Strength, Vec<Vec3>) {
        use super::super::{Calibration, Model, PairLaw, Strength};
        let law = PairLaw {
            g: 2.76e11,
            flow: FlowLaw {
                model: Model::Elastic,
                sy: 2.76e9,
                st: 3.1e9,
                em: EM,
                ey: 7.4e11,
                jc: None,
                c: None,
                m: None,
                tmelt: 925.0,
            },
            tension: 1.0,
        };
        let f = Strength {
            dim: 1,
            cal: Calibration::of(1),
            n_regions: 1,
            laws: vec![Some(law)],
            g_max: vec![law.g],
            plastic: false,
            quiet_decay: false,
            rate_on: false,
            temp_on: false,
            fracture: vec![true],
            flaws: Vec::new(),
            seed: 1,
            mirrors: Vec::new(),
            ensemble: false,
        };
        (f, vec![Vec3::zeros(), Vec3::new(r, 0.0, 0.0)])
    }

    const EM: f64 = 0.01;
    const DX: f64 = 0.1;

    /// Two particles of the tests' aluminium at rest at `x`.
    static REST: [Vec3; 2] = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.0)];
    fn at_rest<'a>(x: &'a [Vec3], flaw: &'a [f64]) -> super::super::View<'a> {
        super::super::View {
            x,
            v: &REST,
            h: &[DX; 2],
            m: &[0.27; 2],
            region: &[0; 2],
            rho: &[2.7; 2],
            t: &[300.0; 2],
            phase: &[0; 2],
            flaw,
        }
    }

    /// The strength acceleration of particle 0 and the bond's trial flag.
    fn pull(
        f: &super::super::Strength,
        bonds: &crate::bonds::BondStore,
        x: &[Vec3],
    ) -> (f64, bool) {
        let kernel = crate::kernel::KernelChoice::analytic(1).unwrap();
        let view = at_rest(x, &[]);
        let (rows, trial) = f.evaluate(&view, &[5.35e5; 2], bonds, &kernel, &Share::whole(bonds));
        let t = trial.expect("fracture makes a trial");
        (rows[0].dv.x, t.fracture.unwrap().broken[0])
    }

    /// One bond through tension past Em and back into compression: it
    /// breaks once the elongation exceeds Em, stays broken (commit is
    /// monotone) and carries no deviatoric force in compression; an
    /// unbroken bond in compression never breaks and pushes.
    #[test]
    fn single_bond_breaks_in_tension_and_stays_broken_in_compression() {
        let (f, x0) = two_particles(DX);
        let mut bonds =
            crate::bonds::BondStore::from_pairs(2, &[(0, 1)], &x0, f.bond_groups()).unwrap();
        bonds.state_mut().vsp.as_mut().unwrap().stiff = vec![1.0];
        assert!(bonds.groups().fracture);
        let at = |r: f64| vec![Vec3::zeros(), Vec3::new(r, 0.0, 0.0)];
        // compression, far beyond any strain: never breaks, pushes 0 away (−x)
        let (a, br) = pull(&f, &bonds, &at(0.5 * DX));
        assert!(!br && a < 0.0, "compression: a = {a}, broken {br}");
        // tension below Em: intact, pulls 0 toward 1 (+x)
        let (a, br) = pull(&f, &bonds, &at(DX * (1.0 + 0.5 * EM)));
        assert!(!br && a > 0.0, "below Em: a = {a}");
        assert!(!bonds.commit(&{
            let mut t = bonds.trial();
            t.fracture.as_mut().unwrap().broken[0] = br;
            t
        }));
        // past Em: the trial breaks it; the stage still pulls (committed intact)
        let x_far = at(DX * (1.0 + 1.5 * EM));
        let kernel = crate::kernel::KernelChoice::analytic(1).unwrap();
        let (a, br) = pull(&f, &bonds, &x_far);
        assert!(br && a > 0.0);
        let view = at_rest(&x_far, &[]);
        let (_, trial) = f.evaluate(&view, &[5.35e5; 2], &bonds, &kernel, &Share::whole(&bonds));
        assert!(bonds.commit(&trial.unwrap()), "the break changes the state");
        assert!(bonds.state().fracture.as_ref().unwrap().broken[0]);
        // back into compression and at rest length: broken, no force
        for r in [DX * (1.0 + 1.5 * EM), DX, 0.8 * DX] {
            let (a, br) = pull(&f, &bonds, &at(r));
            assert!(br, "stays broken at r = {r}");
            assert_eq!(a, 0.0, "no deviatoric force at r = {r}");
        }
        // a trial that says intact cannot mend it
        let mut t = bonds.trial();
        t.fracture.as_mut().unwrap().broken[0] = false;
        assert!(!bonds.commit(&t));
        assert!(bonds.state().fracture.as_ref().unwrap().broken[0]);
        // nfrac counts it at both ends
        let d = f.diagnostics(&view, &bonds, &kernel);
        assert_eq!(d.nfrac, vec![1, 1]);
    }

    /// `weibull` raises a bond's Em by its weaker end's factor; weibull2
    /// leaves Em alone (it scales Sy and St only).
    #[test]
    fn weibull_scales_em_and_weibull2_scales_strength_only() {
        let (mut f, x0) = two_particles(DX);
        let mut bonds =
            crate::bonds::BondStore::from_pairs(2, &[(0, 1)], &x0, f.bond_groups()).unwrap();
        bonds.state_mut().vsp.as_mut().unwrap().stiff = vec![1.0];
        let kernel = crate::kernel::KernelChoice::analytic(1).unwrap();
        let x = vec![Vec3::zeros(), Vec3::new(DX * (1.0 + 1.5 * EM), 0.0, 0.0)];
        let broken_with = |f: &super::super::Strength, flaw: &[f64]| {
            let view = at_rest(&x, flaw);
            let (_, t) = f.evaluate(&view, &[5.35e5; 2], &bonds, &kernel, &Share::whole(&bonds));
            t.unwrap().fracture.unwrap().broken[0]
        };
        f.flaws = vec![Some(Weibull::from_args(FlawKind::Strain, &[]))];
        // factors 1.4 and 2: Em × 1.4 > 1.5 Em? no: 1.4 Em < 1.5 Em breaks
        assert!(broken_with(&f, &[1.4, 2.0]));
        assert!(!broken_with(&f, &[1.6, 2.0]));
        f.flaws = vec![Some(Weibull::from_args(FlawKind::Strength, &[]))];
        assert!(broken_with(&f, &[1.6, 2.0]));
        let s = scale_strength(&f.laws[0].unwrap().flow, 1.5);
        assert_eq!((s.sy, s.st, s.em), (1.5 * 2.76e9, 1.5 * 3.1e9, EM));
    }

    #[test]
    fn compression_never_breaks_tension_breaks_beyond_em() {
        let r0 = 0.01;
        for em in [0.0, 1e-3, 0.12] {
            assert!(!bond_breaks(r0, r0, em));
            assert!(!bond_breaks(0.5 * r0, r0, em));
            assert!(!bond_breaks(r0 * (1.0 + 0.999 * em), r0, em));
            assert!(bond_breaks(r0 * (1.0 + 1.001 * em) + 1e-15, r0, em));
        }
    }

    /// Kolmogorov's limit of √n·D at the 1 % level (the asymptotic
    /// critical value of the one-sample Kolmogorov–Smirnov test, 1.628).
    const KS_1PCT: f64 = 1.628;

    /// 1e5 draws (pnum 1..=1e5, seed 7) against the documented CDF, shapes
    /// 1–4 and two widths: the KS statistic below the 1 % critical value.
    #[test]
    fn flaw_draws_follow_the_weibull_law_ks_test() {
        let n = 100_000usize;
        for (width, shape) in [(1.0, 1.0), (1.0, 2.0), (1.0, 3.0), (1.0, 4.0), (0.2, 2.93)] {
            let w = Weibull {
                kind: FlawKind::Strain,
                width,
                shape,
            };
            let mut x: Vec<f64> = (1..=n as u64)
                .map(|p| flaw_factor(7, p, &w) - 1.0)
                .collect();
            x.sort_by(f64::total_cmp);
            let mut d: f64 = 0.0;
            for (k, &xi) in x.iter().enumerate() {
                let f = weibull_cdf(xi, width, shape);
                d = d.max((f - k as f64 / n as f64).abs());
                d = d.max(((k + 1) as f64 / n as f64 - f).abs());
            }
            let stat = (n as f64).sqrt() * d;
            assert!(stat < KS_1PCT, "w {width} k {shape}: √n D = {stat}");
        }
    }

    /// A KS test that can fail: the same draws against a wrong shape.
    #[test]
    fn ks_test_rejects_the_wrong_shape() {
        let n = 100_000usize;
        let w = Weibull::from_args(FlawKind::Strain, &[]);
        let mut x: Vec<f64> = (1..=n as u64)
            .map(|p| flaw_factor(7, p, &w) - 1.0)
            .collect();
        x.sort_by(f64::total_cmp);
        let d = x
            .iter()
            .enumerate()
            .map(|(k, &xi)| (weibull_cdf(xi, 1.0, 2.2) - k as f64 / n as f64).abs())
            .fold(0.0, f64::max);
        assert!((n as f64).sqrt() * d > KS_1PCT);
    }

    #[test]
    fn same_seed_same_factors_other_seed_others() {
        let w = Weibull::from_args(FlawKind::Strength, &[0.5]);
        assert_eq!(w.shape, WEIBULL_SHAPE);
        let a: Vec<f64> = (1..100).map(|p| flaw_factor(3, p, &w)).collect();
        let b: Vec<f64> = (1..100).map(|p| flaw_factor(3, p, &w)).collect();
        let c: Vec<f64> = (1..100).map(|p| flaw_factor(4, p, &w)).collect();
        assert_eq!(a, b);
        assert!(a.iter().zip(&c).filter(|(x, y)| x != y).count() > 95);
        assert!(a.iter().all(|&f| f >= 1.0));
    }

    #[test]
    fn pdf_integrates_to_the_cdf() {
        for shape in [1.0, 2.0, 3.0, 4.0] {
            let (mut s, dx) = (0.0, 1e-4);
            for k in 0..30_000 {
                s += weibull_pdf((k as f64 + 0.5) * dx, 1.0, shape) * dx;
            }
            assert!(
                (s - weibull_cdf(3.0, 1.0, shape)).abs() < 1e-6,
                "{shape}: {s}"
            );
        }
    }

    #[test]
    fn fragments_of_a_chain_cut_twice() {
        // 0-1-2-3-4-5 with bonds (k, k+1); cut (1,2) and (3,4); particle 5 fluid
        let ends: Vec<[u32; 2]> = (0..5).map(|k| [k, k + 1]).collect();
        let broken = [false, true, false, true, false];
        let fluid = [false, false, false, false, false, true];
        let lab = fragment_labels(6, &ends, &broken, &fluid);
        assert_eq!(lab, vec![0, 0, 2, 2, 4, FLUID]);
        let x: Vec<Vec3> = (0..6).map(|k| Vec3::new(k as f64, 0.0, 0.0)).collect();
        let v: Vec<Vec3> = (0..6).map(|k| Vec3::new(0.0, k as f64, 0.0)).collect();
        let m = [1.0, 1.0, 2.0, 2.0, 0.5, 1.0];
        let ph = [0, 0, 0, -10, 0, 10];
        let pn: Vec<u64> = (1..=6).collect();
        let view = FragmentView {
            x: &x,
            v: &v,
            m: &m,
            phase: &ph,
            pnum: &pn,
        };
        let (f, fl) = fragments(&view, &lab);
        assert_eq!(f.len(), 3);
        assert_eq!((f[0].n, f[0].mass, f[0].min_pnum), (2, 4.0, 3));
        assert_eq!(f[0].com.x, 2.5);
        assert_eq!(f[0].phase, -5.0);
        assert_eq!((f[1].mass, f[1].min_pnum), (2.0, 1));
        assert_eq!(f[2].mass, 0.5);
        let fl = fl.unwrap();
        assert_eq!((fl.n, fl.phase), (1, 10.0));
        let (k, big, speed) = summary(&f);
        assert_eq!((k, big), (3, 4.0));
        assert!((speed - (4.0 * 2.5 + 2.0 * 0.5 + 0.5 * 4.0) / 6.5).abs() < 1e-15);
        // nothing broken: one fragment
        let lab = fragment_labels(6, &ends, &[], &[false; 6]);
        assert!(lab.iter().all(|&l| l == 0));
    }
}
