//! TEMPORARY stand-in (replaced by the tree branch).
use crate::particles::Vec3;
pub struct Tree;
impl Tree {
    pub fn build(_pos: &[Vec3], _h: &[f64], _dim: usize) -> Tree {
        Tree
    }
}
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    pub start: Vec<u32>,
    pub j: Vec<u32>,
}
impl NeighbourList {
    pub fn of(&self, i: usize) -> &[u32] {
        &self.j[self.start[i] as usize..self.start[i + 1] as usize]
    }
    pub fn n_pairs(&self) -> usize {
        self.j.len()
    }
}
pub fn neighbour_lists(_t: &Tree, pos: &[Vec3], h: &[f64], n_query: usize, support: f64) -> NeighbourList {
    brute_force_lists(pos, h, n_query, support)
}
pub fn brute_force_lists(pos: &[Vec3], h: &[f64], n_query: usize, support: f64) -> NeighbourList {
    let mut start = vec![0u32];
    let mut j = Vec::new();
    for i in 0..n_query {
        for k in 0..pos.len() {
            if k != i && (pos[i] - pos[k]).norm() < support * 0.5 * (h[i] + h[k]) {
                j.push(k as u32);
            }
        }
        start.push(j.len() as u32);
    }
    NeighbourList { start, j }
}
