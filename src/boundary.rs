//! Boundaries by ghost particles (manual §2.7).
//!
//! A `reflect` wall at x_a = w is modelled by a layer, about 2h deep, of
//! ghost particles that are exact mirror images of the real particles near
//! the wall: position mirrored, the velocity component normal to the wall
//! negated, every other quantity copied. `symmetry x|y|z` is a reflect wall at
//! 0. Walls are applied axis by axis to the real particles *and* the ghosts
//! already made, so that corners of boxes get their diagonal images.
//!
//! A ghost j' of particle j interacts with a real i when
//! |x_i − x_j'| < h_i + h_j (support 2 with the pair length h̄); since
//! |x_i − x_j'| ≥ d_i + d_j (distances to the wall), a particle needs a ghost
//! only when d_j < h_j + h_max. Ghosts carry the index of their source so the
//! density, pressure and sound speed computed for real particles can be copied
//! to them.
//!
//! Only `reflect` is implemented here; the other types of §2.7 are rejected at
//! validation with a clear message until they land.

use crate::particles::Vec3;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Lo,
    Hi,
}

/// A plane wall normal to `axis` at coordinate `pos`; the computational
/// region is on the `side` opposite to... i.e. `Lo` walls bound the region
/// from below (particles have x_axis > pos), `Hi` from above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    pub axis: usize,
    pub side: Side,
    pub pos: f64,
}

/// Ghost particles for one evaluation: appended after the real particles.
#[derive(Debug, Clone, Default)]
pub struct Ghosts {
    pub x: Vec<Vec3>,
    pub v: Vec<Vec3>,
    pub h: Vec<f64>,
    /// Index of the real particle each ghost mirrors.
    pub src: Vec<u32>,
    /// The walls (bits, in wall order) whose reflections make the ghost.
    pub mask: Vec<u8>,
}

impl Ghosts {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    pub fn clear(&mut self) {
        self.x.clear();
        self.v.clear();
        self.h.clear();
        self.src.clear();
        self.mask.clear();
    }
}

/// Make the ghosts of `walls` for real particles (x, v, h). Deterministic:
/// ghosts appear in wall order, then particle order, so any two ghosts keep
/// their relative order whatever others are made.
///
/// With `skin` > 0 the set is made for reuse while particles move (see
/// `physics`): a particle gets a ghost when d < (1 + skin)(h + h_max) + c,
/// c being how far any particle lies beyond the wall.
pub fn make_ghosts(walls: &[Wall], x: &[Vec3], v: &[Vec3], h: &[f64], skin: f64, out: &mut Ghosts) {
    out.clear();
    if walls.is_empty() {
        return;
    }
    debug_assert!(walls.len() <= 8, "a ghost's walls fit in a u8 mask");
    let hmax = h.iter().cloned().fold(0.0, f64::max);
    let dist = |wall: &Wall, p: &Vec3| match wall.side {
        Side::Lo => p[wall.axis] - wall.pos,
        Side::Hi => wall.pos - p[wall.axis],
    };
    for (w, wall) in walls.iter().enumerate() {
        let crossing = x.iter().map(|p| -dist(wall, p)).fold(0.0, f64::max);
        let reach = |hi: f64| (1.0 + skin) * (hi + hmax) + crossing;
        // mirror real particles, then the ghosts made by earlier walls, by
        // the same test, so that every pair with a ghost has its mirror
        // pair and the walls do no work
        let n_prev = out.len();
        for i in 0..x.len() {
            if dist(wall, &x[i]) < reach(h[i]) {
                push_mirror(out, wall, x[i], v[i], h[i], i as u32, 1 << w);
            }
        }
        for g in 0..n_prev {
            let (gx, gv, gh, gs, gm) = (out.x[g], out.v[g], out.h[g], out.src[g], out.mask[g]);
            if dist(wall, &gx) < reach(gh) {
                push_mirror(out, wall, gx, gv, gh, gs, gm | (1 << w));
            }
        }
    }
}

/// Move existing ghosts with their sources: the same reflections, applied
/// in wall order, to the sources' current position and velocity.
pub fn update_ghosts(walls: &[Wall], x: &[Vec3], v: &[Vec3], h: &[f64], g: &mut Ghosts) {
    for k in 0..g.len() {
        let i = g.src[k] as usize;
        let (mut gx, mut gv) = (x[i], v[i]);
        for (w, wall) in walls.iter().enumerate() {
            if g.mask[k] & (1 << w) != 0 {
                gx[wall.axis] = 2.0 * wall.pos - gx[wall.axis];
                gv[wall.axis] = -gv[wall.axis];
            }
        }
        g.x[k] = gx;
        g.v[k] = gv;
        g.h[k] = h[i];
    }
}

/// Bounce particles that have crossed a wall back into the domain: position
/// mirrored, normal velocity reversed (a specular reflection, which keeps
/// the kinetic energy). Returns the number of particles bounced.
pub fn bounce(walls: &[Wall], x: &mut [Vec3], v: &mut [Vec3]) -> usize {
    let mut n = 0;
    for wall in walls {
        let a = wall.axis;
        for i in 0..x.len() {
            let beyond = match wall.side {
                Side::Lo => x[i][a] < wall.pos,
                Side::Hi => x[i][a] > wall.pos,
            };
            if beyond {
                x[i][a] = 2.0 * wall.pos - x[i][a];
                v[i][a] = -v[i][a];
                n += 1;
            }
        }
    }
    n
}

fn push_mirror(out: &mut Ghosts, wall: &Wall, x: Vec3, v: Vec3, h: f64, src: u32, mask: u8) {
    let a = wall.axis;
    let mut gx = x;
    gx[a] = 2.0 * wall.pos - x[a];
    let mut gv = v;
    gv[a] = -v[a];
    out.x.push(gx);
    out.v.push(gv);
    out.h.push(h);
    out.src.push(src);
    out.mask.push(mask);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounce_mirrors_crossed_particles_only() {
        let walls = [
            Wall {
                axis: 0,
                side: Side::Lo,
                pos: 0.0,
            },
            Wall {
                axis: 0,
                side: Side::Hi,
                pos: 1.0,
            },
        ];
        let mut x = vec![
            Vec3::new(-0.1, 0.3, 0.0),
            Vec3::new(0.5, 0.0, 0.0),
            Vec3::new(1.2, 0.0, 0.0),
        ];
        let mut v = vec![
            Vec3::new(-2.0, 1.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::new(3.0, 0.0, 0.0),
        ];
        assert_eq!(bounce(&walls, &mut x, &mut v), 2);
        assert!(
            (x[0] - Vec3::new(0.1, 0.3, 0.0)).norm() < 1e-15 && v[0] == Vec3::new(2.0, 1.0, 0.0)
        );
        assert_eq!(
            (x[1], v[1]),
            (Vec3::new(0.5, 0.0, 0.0), Vec3::new(-1.0, 0.0, 0.0))
        );
        assert!((x[2].x - 0.8).abs() < 1e-15 && v[2].x == -3.0);
    }

    /// Every (real, ghost) pair within reach has its mirror pair, also for
    /// particles that have crossed a wall, and corner images are made
    /// whether or not the source lies inside: the walls then do no work.
    #[test]
    fn ghost_pairs_come_in_mirror_pairs() {
        let walls = [
            Wall {
                axis: 0,
                side: Side::Lo,
                pos: 0.0,
            },
            Wall {
                axis: 1,
                side: Side::Lo,
                pos: 0.0,
            },
        ];
        let x = vec![
            Vec3::new(0.05, -0.02, 0.0),
            Vec3::new(0.1, 0.15, 0.0),
            Vec3::new(-0.01, 0.05, 0.0),
        ];
        let v = vec![Vec3::zeros(); 3];
        let h = vec![0.1, 0.12, 0.08];
        let mut g = Ghosts::default();
        make_ghosts(&walls, &x, &v, &h, 0.0, &mut g);
        for i in 0..3 {
            for k in 0..g.len() {
                let j = g.src[k] as usize;
                let r = (x[i] - g.x[k]).norm();
                if r < h[i] + h[j] {
                    // the mirror pair: j with the image of i under the same reflections
                    let flip = |p: Vec3| {
                        Vec3::new(
                            if (g.x[k].x - x[j].x).abs() > 1e-12 {
                                -p.x
                            } else {
                                p.x
                            },
                            if (g.x[k].y - x[j].y).abs() > 1e-12 {
                                -p.y
                            } else {
                                p.y
                            },
                            0.0,
                        )
                    };
                    let image = flip(x[i]);
                    let found = (0..g.len())
                        .any(|m| g.src[m] as usize == i && (g.x[m] - image).norm() < 1e-12);
                    assert!(found, "pair ({i}, ghost {k} of {j}) has no mirror pair");
                }
            }
        }
    }

    #[test]
    fn mirror_images_and_corners() {
        let x = vec![Vec3::new(0.1, 0.1, 0.0), Vec3::new(5.0, 5.0, 0.0)];
        let v = vec![Vec3::new(1.0, 2.0, 0.0), Vec3::zeros()];
        let h = vec![0.2, 0.2];
        let walls = [
            Wall {
                axis: 0,
                side: Side::Lo,
                pos: 0.0,
            },
            Wall {
                axis: 1,
                side: Side::Lo,
                pos: 0.0,
            },
        ];
        let mut g = Ghosts::default();
        make_ghosts(&walls, &x, &v, &h, 0.0, &mut g);
        // particle 0 gets an x-image, a y-image, and the corner image; particle 1 none
        assert_eq!(g.len(), 3);
        assert_eq!(g.x[0], Vec3::new(-0.1, 0.1, 0.0));
        assert_eq!(g.v[0], Vec3::new(-1.0, 2.0, 0.0));
        assert_eq!(g.x[1], Vec3::new(0.1, -0.1, 0.0));
        assert_eq!(g.x[2], Vec3::new(-0.1, -0.1, 0.0));
        assert_eq!(g.v[2], Vec3::new(-1.0, -2.0, 0.0));
        assert!(g.src.iter().all(|&s| s == 0));
        assert_eq!(g.mask, vec![0b01, 0b10, 0b11]);
        // moved with their source, the ghosts are the mirror images again
        let x2 = vec![Vec3::new(0.12, 0.07, 0.0), x[1]];
        let v2 = vec![Vec3::new(0.5, -1.0, 0.0), v[1]];
        update_ghosts(&walls, &x2, &v2, &h, &mut g);
        let mut fresh = Ghosts::default();
        make_ghosts(&walls, &x2, &v2, &h, 0.0, &mut fresh);
        assert_eq!(
            (g.x.clone(), g.v.clone()),
            (fresh.x.clone(), fresh.v.clone())
        );
    }
}
