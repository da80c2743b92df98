//! The `ambient` boundary (manual §2.7, listed among the valid boundary
//! choices with no further word): ghosts beyond the face carry a given
//! far-field state, so the domain sees an unbounded medium at that state —
//! a wave leaves through the face instead of coming back, and a domain at a
//! different pressure relaxes toward the ambient one.
//!
//! A far-field condition that only *imposes* the ambient pressure on the
//! ghosts is a pressure-release (open) end: it returns an acoustic wave
//! inverted at full height. sphc's ghosts carry the characteristic state of
//! the linearised Euler equations (Thompson 1987, J. Comput. Phys. 68, 1;
//! the Riemann-invariant far-field condition of Giles 1990, AIAA J. 28,
//! 2050): across the face the outgoing invariant comes from the domain and
//! the incoming one from the far field. With n the outward normal, u_n the
//! normal velocity and Z = ρc the local acoustic impedance,
//!
//! ```text
//!   J_out = u_n + p / Z   (from the domain: the ghost's source)
//!   J_in  = u_n − p / Z   (from the far field: u_a·n, p_a)
//!   p_g   = Z (J_out − J_in) / 2 = p_a + ½ [ (p_s − p_a) + Z (u_s − u_a)·n ]
//! ```
//!
//! the pressure a ghost carries into its pairs; its density, sound speed
//! and velocity are its source's. The density stays the source's because
//! the pair force reads p_j/ρ_j² with ρ_j the density the ghost's mass and
//! spacing make (the layer's): an isentropic ρ_g = ρ_s + δp/c² would cancel
//! most of δp in p/ρ² (for a γ = 5/3 gas all but a fifth of it, measured:
//! a tube 10 % above the ambient kept 99 % of its excess after 2.5 L/c).
//! The pressure is not taken below the least of p_s, p_a and 0 (the
//! linearisation's limit: a strong inflow against the face must not make a
//! gas far field pull in tension). Checks on the formula: a domain at the
//! ambient state gives ghosts at exactly that state (p_g = p_s = p_a, so a
//! uniform state stays uniform to round-off); a simple wave leaving
//! (p_s − p_a = Z (u_s − u_a)·n) gives p_g = p_s, the ghost continues the
//! wave (no reflection); a domain at rest at p ≠ p_a gives p_g = (p + p_a)/2,
//! the state of the exact linear Riemann problem at the face, so a
//! rarefaction (or compression) runs in and the domain relaxes toward p_a.
//!
//! The ghosts' positions: the layer with zero normal gradient of the
//! number density (Lastiwka, Basa & Quinlan 2009, Int. J. Numer. Meth.
//! Fluids 61, 709; Tafuni et al. 2018), made with several images per
//! source ([`BoundaryKind::layer_images`]). With the sum-of-masses density
//! the pressure force −Σ m_j (p_i/ρ_i² + p_j/ρ_j²)∇W has a part
//! −(p_i/ρ_i²) Σ m_j ∇W set by positions alone and multiplied by the whole
//! pressure: a layer whose number density does not continue the domain's
//! makes a force larger than a sound wave's. (A translated copy of the
//! layer one depth inside, soft_reflect's, shows beyond the face the
//! number density one depth behind it, and sent a 1 % pulse back inverted
//! at 1.42 of its height.) So the particles within the layer's depth of
//! the face are sorted into columns (tangential coordinates rounded to
//! multiples of the setup spacing from a reference particle), and each
//! column's first particle — nearest the face, a crosser not yet removed
//! included — is repeated outward at the column's spacing (its first two
//! particles' distance apart, within [`SPACING_RANGE`] of the setup
//! spacing), with its velocity, as far as the kernel reaches. A lattice at
//! rest or in uniform motion in any direction is continued exactly; a
//! lattice flowing out stays continued while its first particle crosses
//! and is removed. The ghosts are made afresh at every evaluation.
//!
//! A particle crossing the face is removed ([`Crossing::Vented`]) and
//! accounted as outflow with its enthalpy m (e + v²/2 + p/ρ): its energy
//! plus the flow work the domain does against the far field as it leaves
//! (the history's M_out, E_out). Nothing flows in: the ghost layer is never
//! real (an inflow needs `inflow`).
//!
//! The far-field state is `ambient_state FACE DENSITY TEMP [VX [VY [VZ]]]`
//! (the pressure from the EOS of the region next to the face), or by
//! default the state of the particles next to the face at t = 0 (after the
//! initial density sum and EOS, so a domain at rest is at its own ambient
//! exactly): the mean pressure and normal velocity of the first lattice
//! layer inside the face.
//!
//! Not conserved (an open boundary): the ghosts' forces on the domain have
//! no partner, so momentum is exchanged with the outside; Echeck counts the
//! flow work through the enthalpy of what leaves, not the work of a wave
//! leaving without mass (docs/physics.md, "Ambient boundaries").

use super::{BoundaryKind, Crossing, GhostState, Side, SoftReflect};
use crate::particles::Vec3;

/// The far-field state of an ambient face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FarField {
    /// Pressure, dyn/cm².
    pub p: f64,
    /// Velocity, cm/s (only its normal component enters).
    pub v: Vec3,
}

/// A plane ambient boundary: the column layer (module documentation) within
/// `layer`'s plane and depth (its `image`, a translation, gives the ghosts'
/// rate vectors), with the ghosts' pair state set by the far field. `far` is None until the
/// default state (the particles next to the face at t = 0) is settled
/// after initialisation (`config::settle_ambient`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ambient {
    pub layer: SoftReflect,
    pub far: Option<FarField>,
    /// The setup's lattice spacing next to the face, cm: the width of a
    /// column of the layer (tangentially) and the spacing of a column with
    /// a single particle near the face.
    pub spacing: f64,
}

/// The normal spacing of a column's first two particles is taken within
/// these multiples of the setup spacing: a column with a hole (a particle
/// missing after a crossing, a disordered flow) still gets a layer of
/// about the flow's density instead of a gap or a pile.
const SPACING_RANGE: (f64, f64) = (0.5, 2.0);

impl Ambient {
    /// The outward normal's sign along the axis.
    fn outward(&self) -> f64 {
        match self.layer.side {
            Side::Lo => -1.0,
            Side::Hi => 1.0,
        }
    }
    /// The characteristic state of a ghost whose source has state `s`
    /// against the far field `far` (module documentation).
    pub fn characteristic(&self, s: GhostState, far: &FarField) -> GhostState {
        let n = self.outward();
        let axis = self.layer.axis;
        let z = s.rho * s.cs;
        let p = far.p + 0.5 * ((s.p - far.p) + z * n * (s.v[axis] - far.v[axis]));
        GhostState {
            p: p.max(s.p.min(far.p).min(0.0)),
            ..s
        }
    }
}

impl Ambient {
    /// The layer of ghosts beyond the face (module documentation): each
    /// column's first particle repeated outward at its column's spacing.
    fn column_layer(&self, points: &[Vec3], reach: f64, out: &mut Vec<(usize, Vec3)>) {
        let axis = self.layer.axis;
        let dx = self.spacing;
        let near: Vec<usize> = (0..points.len())
            .filter(|&k| self.layer.distance(&points[k]) < self.layer.depth)
            .collect();
        let Some(&first) = near.first() else { return };
        let t_ref = points[first];
        // a column: the particles whose tangential coordinates round to the
        // same multiples of the spacing from the reference point
        let key = |k: usize| -> [i64; 2] {
            let mut c = [0i64; 2];
            for (m, t) in (0..3).filter(|&t| t != axis).enumerate() {
                c[m] = ((points[k][t] - t_ref[t]) / dx).round() as i64;
            }
            c
        };
        let mut cols: Vec<([i64; 2], f64, usize)> = near
            .iter()
            .map(|&k| (key(k), self.layer.distance(&points[k]), k))
            .collect();
        cols.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut n_out = Vec3::zeros();
        n_out[axis] = self.outward();
        let mut s = 0;
        while s < cols.len() {
            let e = (s..cols.len())
                .find(|&q| cols[q].0 != cols[s].0)
                .unwrap_or(cols.len());
            let (d0, k0) = (cols[s].1, cols[s].2);
            let delta = if e - s > 1 {
                (cols[s + 1].1 - d0).clamp(SPACING_RANGE.0 * dx, SPACING_RANGE.1 * dx)
            } else {
                dx
            };
            let mut j = 1.0;
            while j * delta - d0 < reach {
                if j * delta - d0 > 0.0 {
                    out.push((k0, n_out * (j * delta)));
                }
                j += 1.0;
            }
            s = e;
        }
    }
}

impl BoundaryKind for Ambient {
    fn name(&self) -> &'static str {
        "ambient"
    }
    fn axis(&self) -> usize {
        self.layer.axis
    }
    fn distance(&self, x: &Vec3) -> f64 {
        self.layer.distance(x)
    }
    fn wants_image(&self, x: &Vec3, reach: f64) -> bool {
        self.layer.wants_image(x, reach)
    }
    fn image(&self, x: Vec3, v: Vec3) -> (Vec3, Vec3) {
        self.layer.image(x, v)
    }
    fn layer_images(&self, points: &[Vec3], reach: f64, out: &mut Vec<(usize, Vec3)>) -> bool {
        self.column_layer(points, reach, out);
        true
    }
    fn ghost_state(&self, source: GhostState) -> GhostState {
        match &self.far {
            Some(far) => self.characteristic(source, far),
            None => source,
        }
    }
    fn cross(&self, _x: &mut Vec3, _v: &mut Vec3) -> Crossing {
        Crossing::Vented
    }
    fn removes(&self) -> bool {
        true
    }
    fn fresh_ghosts(&self) -> bool {
        true
    }
    fn ambient(&self) -> Option<Ambient> {
        Some(*self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn face(side: Side) -> Ambient {
        Ambient {
            layer: SoftReflect {
                axis: 0,
                side,
                pos: 1.0,
                depth: 0.3,
            },
            far: Some(FarField {
                p: 1e5,
                v: Vec3::new(100.0, 5.0, 0.0),
            }),
            spacing: 0.1,
        }
    }

    fn state(rho: f64, p: f64, cs: f64, vx: f64) -> GhostState {
        GhostState {
            rho,
            p,
            cs,
            v: Vec3::new(vx, 7.0, 0.0),
        }
    }

    /// A source at the ambient state gives a ghost at exactly that state;
    /// a simple wave leaving (δp = Z δu·n) is continued unchanged; a
    /// source at rest at p gives the linear Riemann state (p + p_a)/2.
    #[test]
    fn the_ghost_state_is_the_characteristic_one() {
        for side in [Side::Lo, Side::Hi] {
            let b = face(side);
            let far = b.far.unwrap();
            let (rho, cs) = (1e-3, 3.0e4);
            let same = state(rho, far.p, cs, far.v.x);
            assert_eq!(b.ghost_state(same), same);
            let n = b.outward();
            let dp = 0.01 * far.p;
            let leaving = state(rho, far.p + dp, cs, far.v.x + n * dp / (rho * cs));
            let g = b.ghost_state(leaving);
            assert!((g.p - leaving.p).abs() <= 1e-12 * far.p);
            assert_eq!(g.rho, rho);
            let high = state(rho, 2.0 * far.p, cs, far.v.x);
            let g = b.ghost_state(high);
            assert!((g.p - 1.5 * far.p).abs() <= 1e-12 * far.p);
            assert_eq!((g.rho, g.cs, g.v), (high.rho, high.cs, high.v));
        }
    }

    /// A 2D lattice (spacing 0.1, ending half a spacing inside x = 1) is
    /// continued beyond the face column by column, with each column's first
    /// particle's velocity (the ghosts are translations of it); a column
    /// whose first particle has crossed is
    /// continued from it (the lattice flowing out keeps its spacing).
    #[test]
    fn the_layer_continues_the_lattice_column_by_column() {
        let b = face(Side::Hi);
        let dx = 0.1;
        let mut x = Vec::new();
        for row in 0..2 {
            for k in 0..10 {
                x.push(Vec3::new((k as f64 + 0.5) * dx, row as f64 * dx, 0.0));
            }
        }
        // the first column's lattice has moved out by 0.6 dx: its first
        // particle lies beyond the face
        for p in x.iter_mut().take(10) {
            p.x += 0.6 * dx;
        }
        let reach = 0.27;
        let mut out = Vec::new();
        assert!(b.layer_images(&x, reach, &mut out));
        for (row, first) in [(0usize, 9usize), (1, 19)] {
            let mut gx: Vec<f64> = out
                .iter()
                .filter(|im| im.0 == first)
                .map(|im| (x[first] + im.1).x)
                .collect();
            gx.sort_by(f64::total_cmp);
            let x1 = x[first].x;
            let want: Vec<f64> = (1..)
                .map(|k| x1 + k as f64 * dx)
                .take_while(|g| g - 1.0 < reach)
                .collect();
            assert_eq!(gx.len(), want.len(), "row {row}: {gx:?}");
            for (g, w) in gx.iter().zip(&want) {
                assert!((g - w).abs() < 1e-12, "row {row}: ghost {g}, lattice {w}");
            }
        }
        assert!(out.iter().all(|im| im.0 == 9 || im.0 == 19));
        assert!(out.iter().all(|im| im.1.y == 0.0 && im.1.z == 0.0));
    }

    /// A strong inflow against the face does not give a gas far field a
    /// tension.
    #[test]
    fn a_gas_far_field_pulls_no_tension() {
        let b = face(Side::Hi);
        let g = b.ghost_state(state(1e-3, 1e5, 3e4, -1e6));
        assert_eq!(g.p, 0.0);
    }
}
