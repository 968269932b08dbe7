//! The soil bed as tiled triangle meshes, coloured by soil zone and darkened where rutted.
//!
//! One mesh of a whole beach at the bed's 0.1 m cells is ~1 M vertices; recorders instead cut
//! the bed into square tiles of [`TILE_CELLS`] cells, send every tile once at a coarse stride,
//! and re-send a tile at full resolution only when a pass has deepened a rut inside it by at
//! least [`RESEND_DEPTH_M`]. Both sinks use the same tiles, so Rerun and Foxglove show the same
//! ground. Where a DEM patch's sand stands for the ground, its footprint is cut out of the tiles
//! ([`TerrainTiles::cut`]: the triangles with a corner in it are left out) so its particles,
//! laid below the undisturbed surface, show.

use terrain::heightfield::{Grid, Heightfield};

/// Cells along each side of a tile.
pub const TILE_CELLS: usize = 32;
/// Vertex spacing of an untouched tile, in cells (32 / 8 = 4 × 4 quads per tile).
pub const COARSE_STRIDE: usize = 8;
/// Deepening of a cell's largest sinkage since its tile was last sent that makes the tile be
/// sent again, m. Every rut is therefore drawn within this depth of the truth: 2 mm
/// is 1/50 of the track's 0.1 m grouser-to-hull shading range and below what the viewer shows
/// at beach scale, while sending on every deepening tripled the tiles sent.
pub const RESEND_DEPTH_M: f64 = 2e-3;
/// Rut depth drawn at the darkest shade, m.
const FULL_SHADE_DEPTH_M: f64 = 0.1;

/// One tile's triangle mesh in world coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct TileMesh {
    /// Tile index (along x, along y).
    pub key: (usize, usize),
    /// Vertex positions, m.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals (area-weighted mean of the adjacent faces).
    pub normals: Vec<[f32; 3]>,
    /// Vertex colours, sRGB + alpha.
    pub colors: Vec<[u8; 4]>,
    /// Triangles as vertex indices, counter-clockwise seen from above.
    pub triangles: Vec<[u32; 3]>,
}

/// Colour of soil zone `zone` (`None`: the bed's base soil): sand tones from wet to dry, then
/// green-brown for inland loam; zones past the palette reuse it.
pub fn zone_color(zone: Option<usize>) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 6] = [
        [120, 110, 90],  // submerged seabed
        [150, 135, 105], // swash
        [176, 158, 118], // wet sand
        [222, 200, 150], // dry sand
        [232, 212, 165], // dune
        [140, 140, 90],  // inland
    ];
    zone.map_or([200, 185, 140], |k| PALETTE[k % PALETTE.len()])
}

/// A quadrilateral on the ground, its corners (x, y) in order round it, m.
pub type Quad = [[f64; 2]; 4];

/// Whether `p` lies inside the convex quadrilateral `q` (on the same side of every edge).
fn inside(q: &Quad, p: [f64; 2]) -> bool {
    let side = |k: usize| {
        let (a, b) = (q[k], q[(k + 1) % 4]);
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    };
    let s: [f64; 4] = [0, 1, 2, 3].map(side);
    s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0)
}

/// The tiles of a bed and which of them have been sent at full resolution.
#[derive(Debug, Clone)]
pub struct TerrainTiles {
    grid: Grid,
    tiles: (usize, usize),
    /// Each cell's largest sinkage when its tile was last meshed, m (row-major, x fastest).
    sent: Vec<f32>,
    /// Ground cut out of the mesh (a DEM patch's sand, drawn as particles instead).
    holes: Vec<Quad>,
    /// Tiles last sent with a hole in them.
    holed: Vec<(usize, usize)>,
}

impl TerrainTiles {
    /// Tiles covering `bed`.
    pub fn new(bed: &Heightfield) -> Self {
        let grid = bed.grid();
        let tiles = (grid.nx.div_ceil(TILE_CELLS), grid.ny.div_ceil(TILE_CELLS));
        Self {
            grid,
            tiles,
            sent: vec![0.0; grid.nx * grid.ny],
            holes: Vec::new(),
            holed: Vec::new(),
        }
    }

    /// Cuts `holes` out of the mesh (and fills the last ones back in): the tiles they and the
    /// last ones touch, re-meshed at full resolution, or none if no corner moved by a cell.
    pub fn cut(&mut self, bed: &Heightfield, holes: &[Quad]) -> Vec<TileMesh> {
        let cell = self.grid.cell_m[0].min(self.grid.cell_m[1]);
        let moved = holes.len() != self.holes.len()
            || holes.iter().zip(&self.holes).any(|(a, b)| {
                a.iter()
                    .zip(b)
                    .any(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]) >= cell)
            });
        if !moved {
            return Vec::new();
        }
        self.holes = holes.to_vec();
        let mut keys = std::mem::take(&mut self.holed);
        for q in holes {
            let lo = [0, 1].map(|a| q.iter().map(|p| p[a]).fold(f64::MAX, f64::min));
            let hi = [0, 1].map(|a| q.iter().map(|p| p[a]).fold(f64::MIN, f64::max));
            for key in self.keys_near(
                &[[0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])]],
                [0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1])],
            ) {
                if !self.holed.contains(&key) {
                    self.holed.push(key);
                }
                if !keys.contains(&key) {
                    keys.push(key);
                }
            }
        }
        keys.sort_unstable();
        keys.into_iter().map(|k| self.mesh(bed, k, 1)).collect()
    }

    /// Tiles within `half_m` (x, y) of any of `points`, m.
    fn keys_near(&self, points: &[[f64; 2]], half_m: [f64; 2]) -> Vec<(usize, usize)> {
        let g = self.grid;
        let span = [
            g.cell_m[0] * TILE_CELLS as f64,
            g.cell_m[1] * TILE_CELLS as f64,
        ];
        let mut keys = Vec::new();
        for p in points {
            let range = |axis: usize, n: usize| {
                let lo = ((p[axis] - half_m[axis] - g.origin_m[axis]) / span[axis]).floor();
                let hi = ((p[axis] + half_m[axis] - g.origin_m[axis]) / span[axis]).floor();
                (lo.max(0.0) as usize)..=(hi.max(0.0) as usize).min(n - 1)
            };
            for j in range(1, self.tiles.1) {
                for i in range(0, self.tiles.0) {
                    if !keys.contains(&(i, j)) {
                        keys.push((i, j));
                    }
                }
            }
        }
        keys
    }

    /// Every tile at the coarse stride (the first picture of the ground).
    pub fn all(&self, bed: &Heightfield) -> Vec<TileMesh> {
        (0..self.tiles.1)
            .flat_map(|j| (0..self.tiles.0).map(move |i| (i, j)))
            .map(|key| self.mesh(bed, key, COARSE_STRIDE))
            .collect()
    }

    /// Tiles within `radius_m` of any of `points` (x, y), m, whose ruts deepened since they were
    /// last meshed by [`RESEND_DEPTH_M`] or more, re-meshed at full resolution.
    pub fn changed(
        &mut self,
        bed: &Heightfield,
        points: &[[f64; 2]],
        radius_m: f64,
    ) -> Vec<TileMesh> {
        let mut keys = self.keys_near(points, [radius_m; 2]);
        keys.sort_unstable();
        let mut out = Vec::new();
        for key in keys {
            if self.deepened(bed, key) {
                out.push(self.mesh(bed, key, 1));
            }
        }
        out
    }

    /// The tiles within `radius_m` of `point` (x, y), m, meshed at `stride` cells, as one mesh:
    /// the ground under and around a vehicle.
    pub fn near(
        &self,
        bed: &Heightfield,
        point: [f64; 2],
        radius_m: f64,
        stride: usize,
    ) -> TileMesh {
        let mut patch = TileMesh {
            key: (0, 0),
            positions: Vec::new(),
            normals: Vec::new(),
            colors: Vec::new(),
            triangles: Vec::new(),
        };
        let mut keys = self.keys_near(&[point], [radius_m; 2]);
        keys.sort_unstable();
        for key in keys {
            let m = self.mesh(bed, key, stride);
            let base = patch.positions.len() as u32;
            patch.positions.extend(m.positions);
            patch.normals.extend(m.normals);
            patch.colors.extend(m.colors);
            patch
                .triangles
                .extend(m.triangles.iter().map(|t| t.map(|v| v + base)));
        }
        patch
    }

    fn cell_range(&self, key: (usize, usize)) -> ([usize; 2], [usize; 2]) {
        let lo = [key.0 * TILE_CELLS, key.1 * TILE_CELLS];
        // One cell past the tile, so neighbouring tiles share their seam vertices.
        let hi = [
            (lo[0] + TILE_CELLS).min(self.grid.nx - 1),
            (lo[1] + TILE_CELLS).min(self.grid.ny - 1),
        ];
        (lo, hi)
    }

    /// Whether any of the tile's own cells sank [`RESEND_DEPTH_M`] deeper since the tile was
    /// last meshed; if so, records the tile's sinkages as sent.
    fn deepened(&mut self, bed: &Heightfield, key: (usize, usize)) -> bool {
        let g = self.grid;
        let cells = |a: usize, n: usize| {
            let lo = [key.0, key.1][a] * TILE_CELLS;
            lo..(lo + TILE_CELLS).min(n)
        };
        let depth = |i: usize, j: usize| {
            let [x, y] = centre(&g, i, j);
            bed.max_sinkage(x, y) as f32
        };
        let deepened = cells(1, g.ny).any(|j| {
            cells(0, g.nx).any(|i| depth(i, j) - self.sent[j * g.nx + i] >= RESEND_DEPTH_M as f32)
        });
        if deepened {
            for j in cells(1, g.ny) {
                for i in cells(0, g.nx) {
                    self.sent[j * g.nx + i] = depth(i, j);
                }
            }
        }
        deepened
    }

    /// The tile's mesh through the cell centres every `stride` cells (and always its seams).
    fn mesh(&self, bed: &Heightfield, key: (usize, usize), stride: usize) -> TileMesh {
        let (lo, hi) = self.cell_range(key);
        let axis = |a: usize| {
            let mut v: Vec<usize> = (lo[a]..=hi[a]).step_by(stride.max(1)).collect();
            if v.last() != Some(&hi[a]) {
                v.push(hi[a]);
            }
            v
        };
        let (xs, ys) = (axis(0), axis(1));
        let mut positions = Vec::with_capacity(xs.len() * ys.len());
        let mut colors = Vec::with_capacity(positions.capacity());
        for &j in &ys {
            for &i in &xs {
                let [x, y] = centre(&self.grid, i, j);
                let z = bed.rut_surface(x, y);
                positions.push([x as f32, y as f32, z as f32]);
                let shade = 1.0 - 0.45 * (bed.max_sinkage(x, y) / FULL_SHADE_DEPTH_M).min(1.0);
                let [r, g, b] = zone_color(bed.zone_index(x, y));
                let dim = |c: u8| (f64::from(c) * shade).round() as u8;
                colors.push([dim(r), dim(g), dim(b), 255]);
            }
        }
        let w = xs.len() as u32;
        // A triangle with a corner in a hole is left out.
        let cut: Vec<bool> = positions
            .iter()
            .map(|p| {
                let xy = [f64::from(p[0]), f64::from(p[1])];
                self.holes.iter().any(|q| inside(q, xy))
            })
            .collect();
        let mut triangles = Vec::new();
        for r in 0..ys.len().saturating_sub(1) as u32 {
            for c in 0..w.saturating_sub(1) {
                let a = r * w + c;
                for t in [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]] {
                    if !t.iter().any(|&v| cut[v as usize]) {
                        triangles.push(t);
                    }
                }
            }
        }
        let normals = vertex_normals(&positions, &triangles);
        TileMesh {
            key,
            positions,
            normals,
            colors,
            triangles,
        }
    }
}

/// Centre of cell (i, j), m.
fn centre(g: &Grid, i: usize, j: usize) -> [f64; 2] {
    [
        g.origin_m[0] + (i as f64 + 0.5) * g.cell_m[0],
        g.origin_m[1] + (j as f64 + 0.5) * g.cell_m[1],
    ]
}

fn vertex_normals(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> Vec<[f32; 3]> {
    let mut sum = vec![glam::Vec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|v| glam::Vec3::from(positions[v as usize]));
        // Cross product length is twice the face area: an area-weighted sum.
        let n = (b - a).cross(c - a);
        for v in t {
            sum[*v as usize] += n;
        }
    }
    sum.into_iter()
        .map(|n| n.normalize_or(glam::Vec3::Z).to_array())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use terrain::Soil;

    fn bed() -> Heightfield {
        let soil = Soil::resolve("dry-sand").unwrap();
        Heightfield::new([0.0, -1.0], [0.1, 0.1], 70, 20, 0.0, soil).with_surface(|x, _| 0.1 * x)
    }

    #[test]
    fn coarse_tiles_cover_the_bed_and_follow_its_surface() {
        let bed = bed();
        let tiles = TerrainTiles::new(&bed);
        let all = tiles.all(&bed);
        // 70 × 20 cells → 3 × 1 tiles.
        assert_eq!(all.len(), 3);
        let xmax = all
            .iter()
            .flat_map(|t| t.positions.iter().map(|p| p[0]))
            .fold(f32::MIN, f32::max);
        assert!((xmax - 6.95).abs() < 1e-5, "last cell centre {xmax}");
        for t in &all {
            for p in &t.positions {
                assert!((p[2] - 0.1 * p[0]).abs() < 1e-5);
            }
            let n = t.positions.len() as u32;
            assert!(t.triangles.iter().flatten().all(|&v| v < n));
            // On the plane z = 0.1 x every normal is (−0.1, 0, 1)/|·|.
            let k = 1.0 / (1.0f32 + 0.01).sqrt();
            for m in &t.normals {
                assert!(
                    (m[0] + 0.1 * k).abs() < 1e-4 && m[1].abs() < 1e-4 && (m[2] - k).abs() < 1e-4
                );
            }
        }
    }

    #[test]
    fn a_hole_is_cut_where_asked_and_filled_when_it_moves_on() {
        let bed = bed();
        let mut tiles = TerrainTiles::new(&bed);
        // A 1 × 0.6 m hole in the first tile, turned 30° about its centre (1.5, 0).
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let corner = |x: f64, y: f64| [1.5 + c * x - s * y, s * x + c * y];
        let hole = [
            corner(-0.5, -0.3),
            corner(0.5, -0.3),
            corner(0.5, 0.3),
            corner(-0.5, 0.3),
        ];
        let cut = tiles.cut(&bed, &[hole]);
        assert_eq!(cut.len(), 1);
        let t = &cut[0];
        assert_eq!(t.key, (0, 0));
        let full = 2 * 32 * 19;
        let gone = full - t.triangles.len();
        // Cell-centre vertices 0.1 m apart, 200 triangles per m²: every triangle with a corner
        // inside is gone, more than the 0.6 m² hole's 120 and fewer than the 192 of the hole
        // grown by a cell all round, (1 + 0.2)·(0.6 + 0.2) m².
        assert!((120..192).contains(&gone), "{gone} triangles cut");
        for tri in &t.triangles {
            for &v in tri {
                let p = t.positions[v as usize];
                assert!(!inside(&hole, [f64::from(p[0]), f64::from(p[1])]));
            }
        }
        // Not moved: nothing to send; moved off: the tile is sent whole again.
        assert!(tiles.cut(&bed, &[hole]).is_empty());
        let back = tiles.cut(&bed, &[]);
        assert_eq!(back.len(), 1);
        assert_eq!(back[0].triangles.len(), full);
    }

    #[test]
    fn only_rutted_tiles_near_the_vehicle_are_resent() {
        let mut bed = bed();
        let mut tiles = TerrainTiles::new(&bed);
        assert!(tiles.changed(&bed, &[[1.0, 0.0]], 1.0).is_empty());
        bed.press(1.0, 0.0, 0.3, 0.05);
        bed.end_step();
        bed.end_step();
        let sent = tiles.changed(&bed, &[[1.0, 0.0]], 1.0);
        assert_eq!(sent.len(), 1);
        assert_eq!(sent[0].key, (0, 0));
        // Full resolution: 33 × 20 cell centres (the tile plus the seam column).
        assert_eq!(sent[0].positions.len(), 33 * 20);
        // Unchanged since: nothing to send.
        assert!(tiles.changed(&bed, &[[1.0, 0.0]], 1.0).is_empty());
        // Deepened by less than RESEND_DEPTH_M: not yet; by more, counted from the last send.
        let press = |bed: &mut Heightfield, z: f64| {
            bed.press(1.0, 0.0, 0.3, z);
            bed.end_step();
            bed.end_step();
        };
        press(&mut bed, 0.05 + 0.6 * RESEND_DEPTH_M);
        assert!(tiles.changed(&bed, &[[1.0, 0.0]], 1.0).is_empty());
        press(&mut bed, 0.05 + 1.2 * RESEND_DEPTH_M);
        assert_eq!(tiles.changed(&bed, &[[1.0, 0.0]], 1.0).len(), 1);
    }
}
