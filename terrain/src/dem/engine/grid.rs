//! Cell-list neighbour search and the Verlet pair list with contact history.
//!
//! Particles are binned in cubic cells no smaller than the largest interaction range
//! (2·R_max + skin), so every pair closer than that lies in the same or an adjacent cell
//! (Allen & Tildesley, *Computer Simulation of Liquids*, §5.3). Pairs within
//! Rᵢ + Rⱼ + skin are listed once (i < j) and reused until some particle has moved more
//! than skin/2 since the build, the Verlet criterion that no contact can be missed.

use rayon::prelude::*;

use super::contact::History;
use super::vec3::V3;

/// Cells per axis at most; a far-flung particle enlarges the cells instead of the memory.
const MAX_CELLS_PER_AXIS: f64 = 512.0;

/// Particles binned in a uniform grid (counting sort by cell).
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    origin: V3,
    cell: f64,
    dims: [usize; 3],
    cell_start: Vec<u32>,
    order: Vec<u32>,
}

impl CellGrid {
    /// Bins `pos` in cells of edge at least `cell` m.
    pub fn build(pos: &[V3], cell: f64) -> Self {
        let (lo, hi) = pos.iter().fold(
            (
                V3::new(f64::MAX, f64::MAX, f64::MAX),
                V3::new(f64::MIN, f64::MIN, f64::MIN),
            ),
            |(a, b), &p| (a.min(p), b.max(p)),
        );
        if pos.is_empty() {
            return Self::default();
        }
        let ext = hi - lo;
        let cell = cell.max(ext.x.max(ext.y).max(ext.z) / MAX_CELLS_PER_AXIS);
        let dim = |e: f64| (e / cell).floor() as usize + 1;
        let mut grid = Self {
            origin: lo,
            cell,
            dims: [dim(ext.x), dim(ext.y), dim(ext.z)],
            cell_start: Vec::new(),
            order: Vec::new(),
        };
        let ncell = grid.dims.iter().product::<usize>();
        let ids: Vec<usize> = pos
            .par_iter()
            .map(|&p| grid.linear(grid.cell_of(p)))
            .collect();
        let mut count = vec![0u32; ncell + 1];
        for &c in &ids {
            count[c + 1] += 1;
        }
        for c in 0..ncell {
            count[c + 1] += count[c];
        }
        let mut fill = count.clone();
        let mut order = vec![0u32; pos.len()];
        for (i, &c) in ids.iter().enumerate() {
            order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid.cell_start = count;
        grid.order = order;
        grid
    }

    fn cell_of(&self, p: V3) -> [usize; 3] {
        let c =
            |x: f64, o: f64, d: usize| (((x - o) / self.cell).floor().max(0.0) as usize).min(d - 1);
        [
            c(p.x, self.origin.x, self.dims[0]),
            c(p.y, self.origin.y, self.dims[1]),
            c(p.z, self.origin.z, self.dims[2]),
        ]
    }

    fn linear(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Calls `f` with every particle binned in a cell that overlaps the box `lo..hi`
    /// (a superset of the particles whose centre lies inside it when the grid was built).
    pub fn for_each_in_box(&self, lo: V3, hi: V3, mut f: impl FnMut(u32)) {
        if self.order.is_empty() {
            return;
        }
        let (a, b) = (self.cell_of(lo), self.cell_of(hi));
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    let c = self.linear([x, y, z]);
                    let (s, e) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
                    self.order[s..e].iter().for_each(|&j| f(j));
                }
            }
        }
    }
}

/// The new index of each particle when those with `keep[i]` are kept in order (meaningful
/// for the kept ones only), and how many are kept.
pub(crate) fn renumbering(keep: &[bool]) -> (Vec<u32>, u32) {
    let mut new_id = Vec::with_capacity(keep.len());
    let mut next = 0u32;
    for &k in keep {
        new_id.push(next);
        next += u32::from(k);
    }
    (new_id, next)
}

/// The Verlet pair list (i < j, sorted by i then j) with one history per pair, and its
/// transpose so each particle can sum its pair forces in a fixed order.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    /// Verlet skin, m.
    pub skin: f64,
    /// First particle of each pair.
    pub first: Vec<u32>,
    /// Second particle of each pair (> first).
    pub second: Vec<u32>,
    /// Contact history of each pair (zero while apart).
    pub history: Vec<History>,
    row_start: Vec<u32>,
    col_start: Vec<u32>,
    col_pairs: Vec<u32>,
    ref_pos: Vec<V3>,
    /// The cell grid of the last build (positions then).
    pub grid: CellGrid,
    /// Number of builds so far (identifies the build a cache was made against).
    pub builds: u64,
}

impl NeighbourList {
    /// An empty list with Verlet skin `skin` m.
    pub fn new(skin: f64) -> Self {
        Self {
            skin,
            ..Self::default()
        }
    }

    /// Particle positions at the last build, m (empty before the first or after `retain`).
    pub fn ref_pos(&self) -> &[V3] {
        &self.ref_pos
    }

    /// True when the list is stale: particles were added or removed, or one has moved
    /// farther than skin/2 since the build.
    pub fn needs_rebuild(&self, pos: &[V3]) -> bool {
        if self.ref_pos.len() != pos.len() || self.row_start.len() != pos.len() + 1 {
            return true;
        }
        let lim = 0.25 * self.skin * self.skin;
        pos.par_iter()
            .zip(self.ref_pos.par_iter())
            .any(|(&p, &q)| (p - q).norm2() > lim)
    }

    /// Rebuilds the pairs from `pos`/`radius`, carrying each surviving pair's history over.
    pub fn rebuild(&mut self, pos: &[V3], radius: &[f64]) {
        let rmax = radius.iter().fold(0.0f64, |a, &b| a.max(b));
        let grid = CellGrid::build(pos, 2.0 * rmax + self.skin);
        let skin = self.skin;
        let old = &*self;
        let rows: Vec<Vec<(u32, History)>> = (0..pos.len())
            .into_par_iter()
            .map(|i| {
                let (p, r) = (pos[i], radius[i]);
                let reach = V3::new(1.0, 1.0, 1.0) * (r + rmax + skin);
                let mut js = Vec::new();
                grid.for_each_in_box(p - reach, p + reach, |j| {
                    let ju = j as usize;
                    let cut = r + radius[ju] + skin;
                    if ju > i && (pos[ju] - p).norm2() < cut * cut {
                        js.push(j);
                    }
                });
                js.sort_unstable();
                js.into_iter().map(|j| (j, old.lookup(i, j))).collect()
            })
            .collect();
        let mut first = Vec::new();
        let mut second = Vec::new();
        let mut history = Vec::new();
        for (i, row) in rows.into_iter().enumerate() {
            for (j, h) in row {
                first.push(i as u32);
                second.push(j);
                history.push(h);
            }
        }
        self.first = first;
        self.second = second;
        self.history = history;
        self.index(pos.len());
        self.ref_pos = pos.to_vec();
        self.grid = grid;
        self.builds += 1;
    }

    /// The stored history of pair (i, j), i < j, or zero if it was not listed.
    fn lookup(&self, i: usize, j: u32) -> History {
        if i + 1 >= self.row_start.len() {
            return History::default();
        }
        let (s, e) = (self.row_start[i] as usize, self.row_start[i + 1] as usize);
        match self.second[s..e].binary_search(&j) {
            Ok(k) => self.history[s + k],
            Err(_) => History::default(),
        }
    }

    /// Rebuilds the row and column indices of the current pairs for `n` particles.
    fn index(&mut self, n: usize) {
        let count = |ids: &[u32]| {
            let mut c = vec![0u32; n + 1];
            ids.iter().for_each(|&i| c[i as usize + 1] += 1);
            (0..n).for_each(|i| c[i + 1] += c[i]);
            c
        };
        self.row_start = count(&self.first);
        self.col_start = count(&self.second);
        let mut fill = self.col_start.clone();
        self.col_pairs = vec![0; self.second.len()];
        for (k, &j) in self.second.iter().enumerate() {
            self.col_pairs[fill[j as usize] as usize] = k as u32;
            fill[j as usize] += 1;
        }
    }

    /// Pairs whose first particle is i.
    pub fn row(&self, i: usize) -> std::ops::Range<usize> {
        self.row_start[i] as usize..self.row_start[i + 1] as usize
    }

    /// Pairs whose second particle is i, in increasing pair order.
    pub fn column(&self, i: usize) -> &[u32] {
        &self.col_pairs[self.col_start[i] as usize..self.col_start[i + 1] as usize]
    }

    /// Keeps the pairs (and histories) of kept particles, renumbered; the list is then
    /// rebuilt at the next step, which carries these histories over.
    pub fn retain(&mut self, keep: &[bool]) {
        let (new_id, next) = renumbering(keep);
        let mut w = 0;
        for k in 0..self.first.len() {
            let (i, j) = (self.first[k] as usize, self.second[k] as usize);
            if keep[i] && keep[j] {
                self.first[w] = new_id[i];
                self.second[w] = new_id[j];
                self.history[w] = self.history[k];
                w += 1;
            }
        }
        self.first.truncate(w);
        self.second.truncate(w);
        self.history.truncate(w);
        self.index(next as usize);
        self.ref_pos.clear();
    }
}
