//! The particle-field registry: each per-particle field is declared once
//! (name, type, unit, group, its dump columns) in one [`particle_store!`]
//! invocation, and that declaration generates everything that must list the
//! fields — the store (structure of arrays), `push`/`reserve`, a
//! `permute`/`retain` that keeps every array in step, the length check, the
//! dump columns (writer, reader, header: see `dump.rs`), the Runge–Kutta
//! combination and error norm of the evolved fields, and the `Derived` struct
//! one right-hand-side evaluation produces with its `commit`.
//!
//! Groups (as SWIFT's part/xpart split):
//! * `evolved`: what the stepper integrates (position, velocity, energy, h,
//!   and — in the optional `continuity` group — density). An optional evolved
//!   field is an empty array when its group is off.
//! * `constant`: set at setup, moved with the particle (mass, region, ...).
//! * `derived`: recomputed by every evaluation (ρ, P, T, c, phase).
//! * `trial`: path-dependent state an evaluation proposes (EOS history) and
//!   the run loop commits only when a step is accepted; a commit reports
//!   whether it changed anything, i.e. whether the rates went stale.
//! * `history`: committed state changed only by events between steps
//!   (quiet-start correction r0).
//! * `diagnostic`: by-products of the last evaluation (viscosity, ρ∇·v, a).
//! * `optional GROUP { ... }`: fields that exist only when a deck turns the
//!   group on (`groups.GROUP`); off, their arrays stay empty, they are not
//!   dumped, and they cost nothing.
//!
//! Dump columns are declared with their field: `k => spec` maps component
//! `k` of the value (0 for scalars, 0..3 for vectors) to a column; `spec.pos`
//! is the column's place in the file, kept across versions so that old
//! dumps stay readable and new columns go to the end.

use nalgebra::Vector3;

/// Vectors are always 3D; in 1D and 2D the unused components stay zero.
pub type Vec3 = Vector3<f64>;

/// Particles per parallel work item at the least: below this, rayon's
/// overhead exceeds the work (a 500-particle shock tube).
pub const MIN_CHUNK: usize = 256;

/// A per-particle value type: how many dump columns it spans and how each
/// component reads and writes as an f64 (integers are exact below 2^53).
pub trait FieldValue: Copy + Default + Send + Sync + PartialEq + std::fmt::Debug + 'static {
    const COMPONENTS: usize;
    fn component(&self, k: usize) -> f64;
    fn set_component(&mut self, k: usize, v: f64);
    /// Equal bit for bit (so -0 differs from 0, and NaN equals itself).
    fn bits_eq(&self, o: &Self) -> bool {
        (0..Self::COMPONENTS).all(|k| self.component(k).to_bits() == o.component(k).to_bits())
    }
}

/// Two arrays equal bit for bit.
pub fn same_bits<T: FieldValue>(a: &[T], b: &[T]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.bits_eq(y))
}

impl FieldValue for f64 {
    const COMPONENTS: usize = 1;
    fn component(&self, _: usize) -> f64 {
        *self
    }
    fn set_component(&mut self, _: usize, v: f64) {
        *self = v;
    }
}

impl FieldValue for Vec3 {
    const COMPONENTS: usize = 3;
    fn component(&self, k: usize) -> f64 {
        self[k]
    }
    fn set_component(&mut self, k: usize, v: f64) {
        self[k] = v;
    }
}

/// A symmetric 3×3 tensor in Voigt order (xx, yy, zz, xy, xz, yz): the
/// deviatoric stress of the tensor strength form (`physics::solid`).
pub type Sym3 = nalgebra::Vector6<f64>;

impl FieldValue for Sym3 {
    const COMPONENTS: usize = 6;
    fn component(&self, k: usize) -> f64 {
        self[k]
    }
    fn set_component(&mut self, k: usize, v: f64) {
        self[k] = v;
    }
}

// Integer fields: the reader checks a column is an integer in the column's
// range before `set_component` converts it (ValueKind::Int).
macro_rules! int_field_value {
    ($($t:ty),*) => {$(
        impl FieldValue for $t {
            const COMPONENTS: usize = 1;
            fn component(&self, _: usize) -> f64 {
                *self as f64
            }
            fn set_component(&mut self, _: usize, v: f64) {
                *self = v as $t;
            }
        }
    )*};
}
int_field_value!(u8, u32, u64, i32);

/// Which dumps a column belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The §2.2 variables, in every restart dump.
    Base,
    /// Added by `dump_eos`.
    Eos,
    /// Added by `dump_accel`.
    Accel,
    /// Added by `dump_rad`; computed from position and velocity, ignored on read.
    Rad,
    /// Extra columns in restart dumps only, needed to continue exactly.
    Restart,
}

/// Which problem dimensions a column exists in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DimRule {
    All,
    AtLeast(usize),
}

impl DimRule {
    pub fn admits(self, dim: usize) -> bool {
        match self {
            DimRule::All => true,
            DimRule::AtLeast(d) => dim >= d,
        }
    }
}

/// How a column's values are checked on read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    Real,
    /// An integer in `min..=max` (stored exactly in an f64).
    Int {
        min: i64,
        max: i64,
    },
}

/// 2^53: the largest integer range an f64 holds exactly.
pub const EXACT_INT: i64 = 1 << 53;

/// What a column is, apart from where its values live.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColSpec {
    /// Place in the file (columns are written in increasing `pos`).
    pub pos: u16,
    pub name: &'static str,
    pub group: Group,
    pub dims: DimRule,
    pub kind: ValueKind,
    /// In every plot dump (position, density, phase, region).
    pub plot: bool,
    /// Added to the stored value when written, subtracted when read (region
    /// indices are 0-based in the store and 1-based in files, as in SPHC).
    pub offset: f64,
}

/// A real column of `group` at `pos`.
pub const fn col(pos: u16, name: &'static str, group: Group, dims: DimRule) -> ColSpec {
    ColSpec {
        pos,
        name,
        group,
        dims,
        kind: ValueKind::Real,
        plot: false,
        offset: 0.0,
    }
}

impl ColSpec {
    /// Also in plot dumps.
    pub const fn plot(self) -> ColSpec {
        ColSpec { plot: true, ..self }
    }
    /// An integer column in `min..=max`.
    pub const fn int(self, min: i64, max: i64) -> ColSpec {
        ColSpec {
            kind: ValueKind::Int { min, max },
            ..self
        }
    }
    /// Written as stored + `offset`.
    pub const fn offset(self, offset: f64) -> ColSpec {
        ColSpec { offset, ..self }
    }
}

/// A dump column of store `S`: its spec, unit, accessors, and whether the
/// store holds it (an optional group that is off holds none).
pub struct Column<S> {
    pub spec: ColSpec,
    pub unit: &'static str,
    /// The optional group the column belongs to (None: always present).
    pub optional: Option<&'static str>,
    /// The stored value (without `spec.offset`).
    pub get: fn(&S, usize) -> f64,
    /// Store a value read from a file (without `spec.offset`); a no-op for
    /// computed columns.
    pub set: fn(&mut S, usize, f64),
    /// False for columns computed from others (not read back).
    pub stored: bool,
}

impl<S> std::fmt::Debug for Column<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Column")
            .field("name", &self.spec.name)
            .field("group", &self.spec.group)
            .field("optional", &self.optional)
            .finish()
    }
}

impl<S> Column<S> {
    pub fn name(&self) -> &'static str {
        self.spec.name
    }
}

/// A particle store generated by [`particle_store!`]: what the dump layer
/// and the tests need to treat any store alike.
pub trait Store: Default + Sized + 'static {
    /// Every dump column, in file order.
    fn columns() -> &'static [Column<Self>];
    /// Number of particles.
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Append a particle with every field at its declared default.
    fn push_default(&mut self);
    /// Is optional group `name` on?
    fn group_on(&self, name: &str) -> bool;
    /// Turn optional group `name` on (its arrays filled with defaults);
    /// false if the store has no such group.
    fn enable_group(&mut self, name: &str) -> bool;
    /// Every present array has one entry per particle, or the first that has not.
    fn check_lengths(&self) -> Result<(), (&'static str, usize)>;
}

/// State attached to a store that is not a per-particle array but is keyed
/// by particle index (the bond store): it follows the particles when they
/// are permuted or removed. It is not a dump column (bonds have their own
/// `.nbr` files).
pub trait Attached {
    /// Particle i takes old particle `order[i]`'s place.
    fn permute(&mut self, order: &[u32]);
    /// Only the particles whose flag is set remain, in order.
    fn retain(&mut self, keep: &[bool]);
}

impl<T: Attached> Attached for Option<T> {
    fn permute(&mut self, order: &[u32]) {
        if let Some(t) = self {
            t.permute(order);
        }
    }
    fn retain(&mut self, keep: &[bool]) {
        if let Some(t) = self {
            t.retain(keep);
        }
    }
}

/// `out[i] = v[order[i]]` for every array of a store, in place.
pub fn permute_vec<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
    if v.is_empty() {
        return;
    }
    let new: Vec<T> = order.iter().map(|&k| v[k as usize]).collect();
    *v = new;
}

/// Keep the entries whose `keep` flag is set, in order.
pub fn retain_vec<T>(v: &mut Vec<T>, keep: &[bool]) {
    if v.is_empty() {
        return;
    }
    let mut k = keep.iter();
    v.retain(|_| *k.next().unwrap_or(&false));
}

/// Append `v[k]` for each k of `from` (an empty array stays empty).
pub fn append_copies_vec<T: Copy>(v: &mut Vec<T>, from: &[u32]) {
    if v.is_empty() {
        return;
    }
    for &k in from {
        v.push(v[k as usize]);
    }
}

/// Check that `order` is a permutation of 0..n (a caller's invariant).
pub fn is_permutation(order: &[u32], n: usize) -> bool {
    if order.len() != n {
        return false;
    }
    let mut seen = vec![false; n];
    for &k in order {
        let k = k as usize;
        if k >= n || seen[k] {
            return false;
        }
        seen[k] = true;
    }
    true
}

/// Generates a particle store from one declaration of its fields; see the
/// module documentation and `particles.rs` for the production store.
#[macro_export]
macro_rules! particle_store {
    (
        store $P:ident; evolved $E:ident; rates $R:ident; derived $D:ident; groups $G:ident;
        evolved {
            $( $(#[$em:meta])* $e:ident : $et:ty, rate $er:ident, $eunit:literal,
               present $epres:expr, opt $eopt:expr, err $eerr:expr,
               cols [ $( $ek:literal => $ecol:expr ),* ]; )*
        }
        constant {
            $( $(#[$cm:meta])* $c:ident : $ct:ty = $cdef:expr, $cunit:literal,
               cols [ $( $ck:literal => $ccol:expr ),* ]; )*
        }
        derived {
            $( $(#[$dm:meta])* $d:ident : $dt:ty = $ddef:expr, $dunit:literal,
               cols [ $( $dk:literal => $dcol:expr ),* ]; )*
        }
        trial {
            $( $(#[$tm:meta])* $t:ident : $tt:ty = $tdef:expr, $tunit:literal,
               cols [ $( $tk:literal => $tcol:expr ),* ]; )*
        }
        history {
            $( $(#[$hm:meta])* $hf:ident : $ht:ty = $hdef:expr, $hunit:literal,
               cols [ $( $hk:literal => $hcol:expr ),* ]; )*
        }
        diagnostic {
            $( $(#[$xm:meta])* $x:ident : $xt:ty = $xdef:expr, $xunit:literal,
               cols [ $( $xk:literal => $xcol:expr ),* ]; )*
        }
        optional {
            $( $og:ident {
                $( $(#[$om:meta])* $o:ident : $ot:ty = $odef:expr, $ounit:literal,
                   cols [ $( $ok:literal => $ocol:expr ),* ]; )*
            } )*
        }
        computed {
            $( $cpunit:literal, $cpcol:expr, $cpget:expr; )*
        }
        $( attached {
            $( $(#[$am:meta])* $att:ident : $atty:ty; )*
        } )?
    ) => {
        /// The state the stepper integrates (optional fields are empty when off).
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct $E {
            $( $(#[$em])* pub $e: Vec<$et>, )*
        }

        /// Time derivatives of the evolved state, same layout.
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct $R {
            $( pub $er: Vec<$et>, )*
        }

        impl $E {
            /// Number of particles (of the first, always-present field).
            pub fn len(&self) -> usize {
                let lens = [$( self.$e.len() ),*];
                lens[0]
            }
            pub fn is_empty(&self) -> bool {
                self.len() == 0
            }
            /// `out = y + dt Σ c_k r_k`, field by field; `sel` picks the rates
            /// out of whatever carries them.
            /// Only the particles of `range` are computed (an MPI rank's
            /// share, `crate::parallel`); the others are left as they were.
            pub fn combine<T: Sync>(
                y: &$E,
                dt: f64,
                terms: &[(f64, &T)],
                sel: fn(&T) -> &$R,
                out: &mut $E,
                range: std::ops::Range<usize>,
            ) {
                // each term's rates found once, not per particle and field
                let terms: Vec<(f64, &$R)> = terms.iter().map(|(c, t)| (*c, sel(t))).collect();
                $( $crate::fields::combine_field(&y.$e, dt, &terms, |r| &r.$er, &mut out.$e, range.clone()); )*
            }
            /// The step-error norm (largest over particles and fields) of the
            /// error combination `dt Σ e_k r_k`; `cs` scales velocities and
            /// energies. Over the particles of `range` (an MPI rank's share).
            pub fn error_norm<T: Sync>(
                y: &$E,
                dt: f64,
                terms: &[(f64, &T)],
                sel: fn(&T) -> &$R,
                cs: &[f64],
                range: std::ops::Range<usize>,
            ) -> f64 {
                use rayon::prelude::*;
                // each term's rates found once, not per particle and field
                let terms: Vec<(f64, &$R)> = terms.iter().map(|(c, t)| (*c, sel(t))).collect();
                range
                    .into_par_iter()
                    .with_min_len($crate::fields::MIN_CHUNK)
                    .map(|i| {
                        // folded from NaN: the first field's value, then max
                        let mut err = f64::NAN;
                        $(
                            if !y.$e.is_empty() {
                                let mut d = <$et>::default();
                                for (c, r) in &terms {
                                    d += r.$er[i] * *c;
                                }
                                let f: fn(&$E, usize, f64, f64, $et) -> f64 = $eerr;
                                err = err.max(f(y, i, cs[i], dt, d));
                            }
                        )*
                        err
                    })
                    .reduce(|| 0.0, f64::max)
            }
            /// Reorder: particle i takes the values of old particle `order[i]`.
            pub fn permute(&mut self, order: &[u32]) {
                $( $crate::fields::permute_vec(&mut self.$e, order); )*
            }
            /// Keep the particles whose flag is set.
            pub fn retain(&mut self, keep: &[bool]) {
                $( $crate::fields::retain_vec(&mut self.$e, keep); )*
            }
            /// Append a copy of each particle `from[k]`, in order.
            pub fn append_copies(&mut self, from: &[u32]) {
                $( $crate::fields::append_copies_vec(&mut self.$e, from); )*
            }
        }

        impl $crate::parallel::Fields for $E {
            fn visit_fields(&mut self, v: &mut impl $crate::parallel::FieldVisitor) {
                $( v.visit(&mut self.$e); )*
            }
        }

        impl $crate::parallel::Fields for $R {
            fn visit_fields(&mut self, v: &mut impl $crate::parallel::FieldVisitor) {
                $( v.visit(&mut self.$er); )*
            }
        }

        impl $R {
            /// Zero rates shaped like `y` (an empty optional field stays empty).
            pub fn zeros_like(y: &$E) -> Self {
                $R { $( $er: vec![<$et>::default(); y.$e.len()], )* }
            }
        }

        /// Which optional groups are on.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub struct $G {
            $( pub $og: bool, )*
        }

        /// Fields one right-hand-side evaluation derives from an evolved state.
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct $D {
            $( $(#[$dm])* pub $d: Vec<$dt>, )*
            $( $(#[$tm])* pub $t: Vec<$tt>, )*
            $( $(#[$xm])* pub $x: Vec<$xt>, )*
        }

        impl $crate::parallel::Fields for $D {
            fn visit_fields(&mut self, v: &mut impl $crate::parallel::FieldVisitor) {
                $( v.visit(&mut self.$d); )*
                $( v.visit(&mut self.$t); )*
                $( v.visit(&mut self.$x); )*
            }
        }

        /// Everything the code knows about the particles.
        #[derive(Debug, Clone, PartialEq, Default)]
        pub struct $P {
            /// Evolved state (integrated by the stepper).
            pub s: $E,
            $( $(#[$cm])* pub $c: Vec<$ct>, )*
            $( $(#[$dm])* pub $d: Vec<$dt>, )*
            $( $(#[$tm])* pub $t: Vec<$tt>, )*
            $( $(#[$hm])* pub $hf: Vec<$ht>, )*
            $( $(#[$xm])* pub $x: Vec<$xt>, )*
            $( $( $(#[$om])* pub $o: Vec<$ot>, )* )*
            /// Optional groups that are on.
            pub groups: $G,
            $( $( $(#[$am])* pub $att: $atty, )* )?
        }

        impl $P {
            /// Number of real particles.
            pub fn len(&self) -> usize {
                self.s.len()
            }
            pub fn is_empty(&self) -> bool {
                self.len() == 0
            }
            /// An empty store with room for `capacity` particles.
            pub fn with_capacity(capacity: usize) -> Self {
                let mut p = Self::default();
                p.reserve(capacity);
                p
            }
            /// Room for `n` more particles in every present array.
            pub fn reserve(&mut self, n: usize) {
                $( if ($epres)(self) { self.s.$e.reserve(n); } )*
                $( self.$c.reserve(n); )*
                $( self.$d.reserve(n); )*
                $( self.$t.reserve(n); )*
                $( self.$hf.reserve(n); )*
                $( self.$x.reserve(n); )*
                $( if self.groups.$og { $( self.$o.reserve(n); )* } )*
            }
            /// Append a particle with every field at its declared default.
            pub fn push_default(&mut self) {
                $( if ($epres)(self) { self.s.$e.push(<$et>::default()); } )*
                $( self.$c.push($cdef); )*
                $( self.$d.push($ddef); )*
                $( self.$t.push($tdef); )*
                $( self.$hf.push($hdef); )*
                $( self.$x.push($xdef); )*
                $( if self.groups.$og { $( self.$o.push($odef); )* } )*
            }
            /// Reorder every array: particle i takes old particle `order[i]`'s values.
            pub fn permute(&mut self, order: &[u32]) {
                debug_assert!($crate::fields::is_permutation(order, self.len()));
                self.gather(order);
            }
            /// Rebuild every array from old indices: particle i takes old
            /// particle `order[i]`'s values, and an index may repeat
            /// (particle division: the children start as copies of their
            /// parent). Attached state must follow a permutation only
            /// (division is refused with bonds).
            pub fn gather(&mut self, order: &[u32]) {
                self.s.permute(order);
                $( $crate::fields::permute_vec(&mut self.$c, order); )*
                $( $crate::fields::permute_vec(&mut self.$d, order); )*
                $( $crate::fields::permute_vec(&mut self.$t, order); )*
                $( $crate::fields::permute_vec(&mut self.$hf, order); )*
                $( $crate::fields::permute_vec(&mut self.$x, order); )*
                $( $( $crate::fields::permute_vec(&mut self.$o, order); )* )*
                $( $( $crate::fields::Attached::permute(&mut self.$att, order); )* )?
            }
            /// Keep the particles whose `keep` flag is set, every array in step.
            pub fn retain(&mut self, keep: &[bool]) {
                debug_assert_eq!(keep.len(), self.len());
                self.s.retain(keep);
                $( $crate::fields::retain_vec(&mut self.$c, keep); )*
                $( $crate::fields::retain_vec(&mut self.$d, keep); )*
                $( $crate::fields::retain_vec(&mut self.$t, keep); )*
                $( $crate::fields::retain_vec(&mut self.$hf, keep); )*
                $( $crate::fields::retain_vec(&mut self.$x, keep); )*
                $( $( $crate::fields::retain_vec(&mut self.$o, keep); )* )*
                $( $( $crate::fields::Attached::retain(&mut self.$att, keep); )* )?
            }
            /// Append a copy of each particle `from[k]` (every array, in
            /// order): particles that enter the run (an inflow, §2.7). The
            /// attached state (bonds) does not follow: a caller with bonds
            /// must not grow the set this way.
            pub fn append_copies(&mut self, from: &[u32]) {
                self.s.append_copies(from);
                $( $crate::fields::append_copies_vec(&mut self.$c, from); )*
                $( $crate::fields::append_copies_vec(&mut self.$d, from); )*
                $( $crate::fields::append_copies_vec(&mut self.$t, from); )*
                $( $crate::fields::append_copies_vec(&mut self.$hf, from); )*
                $( $crate::fields::append_copies_vec(&mut self.$x, from); )*
                $( $( $crate::fields::append_copies_vec(&mut self.$o, from); )* )*
            }
            /// Make an evaluation's fields current: derived and diagnostic
            /// fields are copied; trial fields are committed, and the return
            /// value says whether any trial value changed (if so, rates
            /// computed with the old values are stale).
            #[must_use = "a changed commit makes rates computed before it stale"]
            pub fn commit(&mut self, d: &$D) -> bool {
                let mut changed = false;
                $( self.$d.clone_from(&d.$d); )*
                $(
                    if !$crate::fields::same_bits(&self.$t, &d.$t) {
                        changed = true;
                    }
                    self.$t.clone_from(&d.$t);
                )*
                $( self.$x.clone_from(&d.$x); )*
                changed
            }
        }

        impl $crate::fields::Store for $P {
            // one push per declared column
            #[allow(clippy::vec_init_then_push)]
            fn columns() -> &'static [$crate::fields::Column<$P>] {
                use $crate::fields::{Column, FieldValue};
                static COLUMNS: std::sync::OnceLock<Vec<Column<$P>>> = std::sync::OnceLock::new();
                COLUMNS.get_or_init(|| {
                    let mut v: Vec<Column<$P>> = Vec::new();
                    $( $(
                        v.push(Column {
                            spec: $ecol,
                            unit: $eunit,
                            optional: $eopt,
                            get: |p: &$P, i: usize| FieldValue::component(&p.s.$e[i], $ek),
                            set: |p: &mut $P, i: usize, x: f64| FieldValue::set_component(&mut p.s.$e[i], $ek, x),
                            stored: true,
                        });
                    )* )*
                    $( $( v.push(Column { spec: $ccol, unit: $cunit, optional: None,
                            get: |p: &$P, i: usize| FieldValue::component(&p.$c[i], $ck),
                            set: |p: &mut $P, i: usize, x: f64| FieldValue::set_component(&mut p.$c[i], $ck, x),
                            stored: true }); )* )*
                    $( $( v.push(Column { spec: $dcol, unit: $dunit, optional: None,
                            get: |p: &$P, i: usize| FieldValue::component(&p.$d[i], $dk),
                            set: |p: &mut $P, i: usize, x: f64| FieldValue::set_component(&mut p.$d[i], $dk, x),
                            stored: true }); )* )*
                    $( $( v.push(Column { spec: $tcol, unit: $tunit, optional: None,
                            get: |p: &$P, i: usize| FieldValue::component(&p.$t[i], $tk),
                            set: |p: &mut $P, i: usize, x: f64| FieldValue::set_component(&mut p.$t[i], $tk, x),
                            stored: true }); )* )*
                    $( $( v.push(Column { spec: $hcol, unit: $hunit, optional: None,
                            get: |p: &$P, i: usize| FieldValue::component(&p.$hf[i], $hk),
                            set: |p: &mut $P, i: usize, x: f64| FieldValue::set_component(&mut p.$hf[i], $hk, x),
                            stored: true }); )* )*
                    $( $( v.push(Column { spec: $xcol, unit: $xunit, optional: None,
                            get: |p: &$P, i: usize| FieldValue::component(&p.$x[i], $xk),
                            set: |p: &mut $P, i: usize, x: f64| FieldValue::set_component(&mut p.$x[i], $xk, x),
                            stored: true }); )* )*
                    $( $( $( v.push(Column { spec: $ocol, unit: $ounit, optional: Some(stringify!($og)),
                            get: |p: &$P, i: usize| FieldValue::component(&p.$o[i], $ok),
                            set: |p: &mut $P, i: usize, x: f64| FieldValue::set_component(&mut p.$o[i], $ok, x),
                            stored: true }); )* )* )*
                    $( v.push(Column { spec: $cpcol, unit: $cpunit, optional: None,
                            get: $cpget,
                            set: |_: &mut $P, _: usize, _: f64| {},
                            stored: false }); )*
                    v.sort_by_key(|c| c.spec.pos);
                    v
                })
            }
            fn len(&self) -> usize {
                $P::len(self)
            }
            fn push_default(&mut self) {
                $P::push_default(self)
            }
            fn group_on(&self, name: &str) -> bool {
                $( if name == stringify!($og) { return self.groups.$og; } )*
                false
            }
            fn enable_group(&mut self, name: &str) -> bool {
                let n = self.len();
                let mut found = false;
                $( if name == stringify!($og) {
                    self.groups.$og = true;
                    $( self.$o = vec![$odef; n]; )*
                    found = true;
                } )*
                if found {
                    $( if $eopt == Some(name) {
                        self.s.$e = vec![<$et>::default(); n];
                    } )*
                }
                found
            }
            fn check_lengths(&self) -> Result<(), (&'static str, usize)> {
                let n = self.len();
                $( if self.s.$e.len() != if ($epres)(self) { n } else { 0 } {
                    return Err((concat!("s.", stringify!($e)), self.s.$e.len()));
                } )*
                $( if self.$c.len() != n { return Err((stringify!($c), self.$c.len())); } )*
                $( if self.$d.len() != n { return Err((stringify!($d), self.$d.len())); } )*
                $( if self.$t.len() != n { return Err((stringify!($t), self.$t.len())); } )*
                $( if self.$hf.len() != n { return Err((stringify!($hf), self.$hf.len())); } )*
                $( if self.$x.len() != n { return Err((stringify!($x), self.$x.len())); } )*
                $( if self.groups.$og { $( if self.$o.len() != n { return Err((stringify!($o), self.$o.len())); } )* } )*
                Ok(())
            }
        }
    };
}

/// `out = base + dt Σ c_k r_k` for one field, on the particles of `range`.
pub fn combine_field<T, R: Sync>(
    base: &[T],
    dt: f64,
    terms: &[(f64, &R)],
    sel: impl Fn(&R) -> &Vec<T> + Sync,
    out: &mut Vec<T>,
    range: std::ops::Range<usize>,
) where
    T: Copy + Default + Send + Sync + std::ops::AddAssign + std::ops::Mul<f64, Output = T>,
{
    use rayon::prelude::*;
    out.resize(base.len(), T::default());
    if base.is_empty() {
        return;
    }
    // each term's factor dt·c and its rates of `range`, found once (the
    // same products, added in the same order, as term by term per particle)
    let rs: Vec<(f64, &[T])> = terms
        .iter()
        .map(|(c, r)| (dt * c, &sel(r)[range.clone()]))
        .collect();
    let (out, base) = (&mut out[range.clone()], &base[range]);
    let chunks = out
        .par_chunks_mut(MIN_CHUNK)
        .zip(base.par_chunks(MIN_CHUNK))
        .enumerate();
    match rs.as_slice() {
        [(c1, r1)] => chunks.for_each(|(b, (o, y))| {
            let k0 = b * MIN_CHUNK;
            for (k, (o, &y)) in o.iter_mut().zip(y).enumerate() {
                let mut acc = y;
                acc += r1[k0 + k] * *c1;
                *o = acc;
            }
        }),
        [(c1, r1), (c2, r2)] => chunks.for_each(|(b, (o, y))| {
            let k0 = b * MIN_CHUNK;
            let (r1, r2) = (&r1[k0..k0 + o.len()], &r2[k0..k0 + o.len()]);
            for (k, (o, &y)) in o.iter_mut().zip(y).enumerate() {
                let mut acc = y;
                acc += r1[k] * *c1;
                acc += r2[k] * *c2;
                *o = acc;
            }
        }),
        [(c1, r1), (c2, r2), (c3, r3)] => chunks.for_each(|(b, (o, y))| {
            let k0 = b * MIN_CHUNK;
            let n = o.len();
            let (r1, r2, r3) = (&r1[k0..k0 + n], &r2[k0..k0 + n], &r3[k0..k0 + n]);
            for (k, (o, &y)) in o.iter_mut().zip(y).enumerate() {
                let mut acc = y;
                acc += r1[k] * *c1;
                acc += r2[k] * *c2;
                acc += r3[k] * *c3;
                *o = acc;
            }
        }),
        _ => chunks.for_each(|(b, (o, y))| {
            let k0 = b * MIN_CHUNK;
            for (k, (o, &y)) in o.iter_mut().zip(y).enumerate() {
                let mut acc = y;
                for (c, r) in &rs {
                    acc += r[k0 + k] * *c;
                }
                *o = acc;
            }
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rates of a term that is its rates.
    #[allow(clippy::ptr_arg)] // the selector's type is `combine_field`'s
    fn itself(r: &Vec<f64>) -> &Vec<f64> {
        r
    }

    /// Particles enough for several chunks of MIN_CHUNK and a ragged end.
    const N: usize = 3 * MIN_CHUNK + 17;

    /// `y + dt Σ c_k r_k` of one particle as its definition reads: each
    /// product dt·c_k times the rate, added to y in the terms' order.
    fn by_definition(y: f64, dt: f64, terms: &[(f64, &Vec<f64>)], i: usize) -> f64 {
        let mut acc = y;
        for (c, r) in terms {
            acc += r[i] * (dt * c);
        }
        acc
    }

    /// The combination of every count of terms (the unrolled paths of one,
    /// two and three terms and the general one) is bit for bit the sum by
    /// definition, on the particles of the range only, for any pool size.
    #[test]
    fn combination_is_the_sum_in_the_terms_order() {
        // values whose sums round differently in another order
        let val = |s: usize, i: usize| {
            ((i * 7919 + s * 104_729) % 1000) as f64 * 1.1e-3 + 1e-9 * s as f64
        };
        let y: Vec<f64> = (0..N).map(|i| 1.0 + val(0, i)).collect();
        let rates: Vec<Vec<f64>> = (1..=4)
            .map(|s| (0..N).map(|i| val(s, i) - 0.5).collect())
            .collect();
        let weights = [0.25, -1.0 / 3.0, 2.0 / 7.0, 0.1];
        let dt = 0.37;
        let range = 5..N - 3;
        for k in 1..=4 {
            let terms: Vec<(f64, &Vec<f64>)> = (0..k).map(|j| (weights[j], &rates[j])).collect();
            for threads in [1, 3] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let mut out = vec![-7.0; N];
                pool.install(|| combine_field(&y, dt, &terms, itself, &mut out, range.clone()));
                for i in 0..N {
                    let want = if range.contains(&i) {
                        by_definition(y[i], dt, &terms, i)
                    } else {
                        -7.0
                    };
                    assert_eq!(out[i].to_bits(), want.to_bits(), "{k} terms, particle {i}");
                }
            }
        }
    }
}
