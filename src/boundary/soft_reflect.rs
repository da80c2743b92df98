//! The `soft_reflect` boundary (manual §2.7): "similar to a reflect
//! boundary, except that the particles in the boundary layer move in the
//! same direction as the particles near the boundary, and particles
//! crossing the boundary are dropped" — the flow field extended a small
//! distance beyond the face, so that outflow leaves (the bow wave of the
//! §2.7 wind tunnel passes out through the side walls instead of coming
//! back), flow parallel to the face is unaffected, and nothing flows in.
//!
//! Why not a mirror with the normal velocity kept. A mirror ghost of a
//! particle approaching the face approaches the face from the other side,
//! whatever velocity it is given: its *position* still closes on its
//! source, so the sum-of-masses density of the particles at the face
//! rises and the pair pressure force (which depends on positions only)
//! pushes them back exactly as a reflect wall does — a pile-up against a
//! wall that merely lacks the viscosity. A ghost layer that lets the flow
//! out must *move* outward with it.
//!
//! So the boundary layer is a translated copy of the layer of fluid next
//! to the face: the particles within [`SoftReflect::depth`] of the face
//! (a whole number of the setup's lattice spacings next to it, at least
//! [`GHOST_DEPTH`] h) appear one depth beyond it, with their velocity,
//! density, pressure and sound speed unchanged. The ghost moves as its
//! source does, so a uniform flow in any direction, its lattice included,
//! continues across the face unchanged: the particles at the face have a
//! full kernel of neighbours at the local state, a shock or a wave reaching
//! the face meets the state just behind it (a zeroth-order extrapolation
//! over one depth, the manual's "does not account for gradients in the
//! flow"), and a particle that crosses the face is removed (accounted as
//! outflow: the history's M_out, E_out, so Echeck stays closed for what
//! leaves). Nothing flows in: the ghost layer is never real.
//!
//! The band's members change as particles move through it, so the ghosts
//! and neighbour lists are made afresh at every evaluation of a run with a
//! soft_reflect face (a reused set would leave holes at the face and put
//! the ghosts of particles that moved past the band's inner edge inside the
//! domain). Between a particle's crossing and its removal at the end of the
//! step it and the ghost of the particle one depth behind it overlap: a
//! density blip at the face for part of one step.
//!
//! Not conserved: the ghosts' forces on the domain have no partner (an
//! open boundary), so momentum and the flow work p·u·A through the face
//! are exchanged with the outside; Echeck counts what the removed
//! particles take with them, not that work.

use super::{BoundaryKind, Crossing, Side};
use crate::particles::Vec3;

/// Least depth of the translated layer in units of h: the kernel's support
/// 2h with a fifth to spare for h growing near the face.
pub const GHOST_DEPTH: f64 = 2.4;

/// A plane soft-reflect boundary normal to `axis` at coordinate `pos`; its
/// ghosts are the layer `depth` cm deep inside, translated `depth` beyond.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoftReflect {
    pub axis: usize,
    pub side: Side,
    pub pos: f64,
    pub depth: f64,
}

impl SoftReflect {
    /// The layer depth for lattice spacing `dx` and h = h_inp·dx: the
    /// fewest whole spacings covering [`GHOST_DEPTH`]·h (so the translated
    /// lattice continues the lattice inside).
    pub fn depth_for(dx: f64, h_inp: f64) -> f64 {
        const ROUNDING: f64 = 1e-9;
        (GHOST_DEPTH * h_inp - ROUNDING).ceil() * dx
    }
    /// The displacement from a source to its ghost (one depth outward).
    fn shift(&self) -> f64 {
        match self.side {
            Side::Lo => -self.depth,
            Side::Hi => self.depth,
        }
    }
}

impl BoundaryKind for SoftReflect {
    fn name(&self) -> &'static str {
        "soft_reflect"
    }
    fn axis(&self) -> usize {
        self.axis
    }
    fn distance(&self, x: &Vec3) -> f64 {
        self.side.distance(x[self.axis], self.pos)
    }
    /// The particles whose translated images land within `reach` of the
    /// face: those between depth − reach and depth inside.
    fn wants_image(&self, x: &Vec3, reach: f64) -> bool {
        let d = self.distance(x);
        d < self.depth && d >= self.depth - reach
    }
    fn image(&self, x: Vec3, v: Vec3) -> (Vec3, Vec3) {
        let mut gx = x;
        gx[self.axis] += self.shift();
        (gx, v)
    }
    fn cross(&self, _x: &mut Vec3, _v: &mut Vec3) -> Crossing {
        Crossing::Removed
    }
    fn removes(&self) -> bool {
        true
    }
    fn fresh_ghosts(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Boundaries, Ghosts};
    use super::*;
    use std::sync::Arc;

    /// A lattice with spacing dx ending half a spacing inside the face: the
    /// ghosts continue it beyond the face, spacing dx, with the sources'
    /// velocities, and only as deep as the kernel reaches.
    #[test]
    fn the_layer_continues_the_lattice_beyond_the_face() {
        let dx = 0.1;
        let h_inp = 1.25;
        let h = h_inp * dx;
        let depth = SoftReflect::depth_for(dx, h_inp);
        assert!((depth / dx - 3.0).abs() < 1e-12, "2.4·1.25 = 3 spacings");
        let b = SoftReflect {
            axis: 0,
            side: Side::Hi,
            pos: 1.0,
            depth,
        };
        let x: Vec<Vec3> = (0..10)
            .map(|k| Vec3::new((k as f64 + 0.5) * dx, 0.0, 0.0))
            .collect();
        let v = vec![Vec3::new(3.0, 1.0, 0.0); x.len()];
        let hs = vec![h; x.len()];
        let mut g = Ghosts::default();
        Boundaries::new(vec![Arc::new(b)]).make_ghosts(&x, &v, &hs, 0.2, &mut g);
        let mut gx: Vec<f64> = g.x.iter().map(|p| p.x).collect();
        gx.sort_by(f64::total_cmp);
        assert_eq!(gx.len(), 3);
        for (k, xg) in gx.iter().enumerate() {
            let want = 1.0 + (k as f64 + 0.5) * dx;
            assert!(
                (xg - want).abs() < 1e-12,
                "ghost {k} at {xg}, lattice {want}"
            );
        }
        assert!(g.v.iter().all(|w| *w == Vec3::new(3.0, 1.0, 0.0)));
        let mut y = x.clone();
        let mut w = v.clone();
        y[9].x = 1.01;
        let crossed = Boundaries::new(vec![Arc::new(b)]).act_on_crossings(&mut y, &mut w);
        assert_eq!(crossed, vec![(9, Crossing::Removed)]);
    }
}
