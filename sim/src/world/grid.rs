//! A uniform grid over the posts, so that finding the posts near a point costs the same with
//! ten thousand posts as with ten: the engines ask it for the posts near each segment instead
//! of looking at every post.

use super::posts::Post;
use glam::DVec2;

/// The most cells a grid may have; a layout spread wider gets larger cells.
const MAX_CELLS: usize = 1 << 20;

/// Posts bucketed by square cells over their bounding box (compressed rows: the posts of cell
/// `c` are `indices[starts[c]..starts[c + 1]]`, in increasing order).
#[derive(Clone, Debug)]
pub struct PostGrid {
    min: DVec2,
    cell: f64,
    nx: usize,
    nz: usize,
    starts: Vec<u32>,
    indices: Vec<u32>,
    /// The largest post radius, m.
    pub max_radius: f64,
}

impl PostGrid {
    /// A grid over `posts` with cells of about `cell` m (larger if the posts spread so wide
    /// that the grid would have more than about a million cells).
    pub fn new(posts: &[Post], cell: f64) -> Self {
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        let mut max_radius: f64 = 0.0;
        for p in posts {
            lo = lo.min(p.centre);
            hi = hi.max(p.centre);
            max_radius = max_radius.max(p.radius);
        }
        if posts.is_empty() {
            (lo, hi) = (DVec2::ZERO, DVec2::ZERO);
        }
        let span = hi - lo;
        let mut cell = cell.max(1e-3);
        while ((span.x / cell).floor() + 1.0) * ((span.y / cell).floor() + 1.0) > MAX_CELLS as f64 {
            cell *= 2.0;
        }
        let nx = (span.x / cell).floor() as usize + 1;
        let nz = (span.y / cell).floor() as usize + 1;
        let index = |p: DVec2| {
            let q = (p - lo) / cell;
            (q.y as usize).min(nz - 1) * nx + (q.x as usize).min(nx - 1)
        };
        let mut counts = vec![0u32; nx * nz + 1];
        for p in posts {
            counts[index(p.centre) + 1] += 1;
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let starts = counts.clone();
        let mut fill = counts;
        let mut indices = vec![0u32; posts.len()];
        for (k, p) in posts.iter().enumerate() {
            let c = index(p.centre);
            indices[fill[c] as usize] = k as u32;
            fill[c] += 1;
        }
        Self {
            min: lo,
            cell,
            nx,
            nz,
            starts,
            indices,
            max_radius,
        }
    }

    /// Calls `visit` with the index of every post whose centre may lie within `radius` of
    /// `point` (and some farther ones: every post in the cells the disc overlaps).
    pub fn near(&self, point: DVec2, radius: f64, mut visit: impl FnMut(usize)) {
        let lo = (point - radius - self.min) / self.cell;
        let hi = (point + radius - self.min) / self.cell;
        if !(hi.x >= 0.0 && hi.y >= 0.0) || lo.x >= self.nx as f64 || lo.y >= self.nz as f64 {
            return;
        }
        let (i0, j0) = (lo.x.max(0.0) as usize, lo.y.max(0.0) as usize);
        let (i1, j1) = (
            (hi.x as usize).min(self.nx - 1),
            (hi.y as usize).min(self.nz - 1),
        );
        for j in j0..=j1 {
            let row = j * self.nx;
            let (a, b) = (
                self.starts[row + i0] as usize,
                self.starts[row + i1 + 1] as usize,
            );
            for &k in &self.indices[a..b] {
                visit(k as usize);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::Stream;

    #[test]
    fn finds_every_post_a_brute_force_search_finds() {
        let mut stream = Stream::new(3);
        let posts: Vec<Post> = (0..500)
            .map(|_| Post {
                centre: DVec2::new(stream.uniform() * 4.0 - 2.0, stream.uniform() * 3.0),
                radius: 0.01 + 0.02 * stream.uniform(),
            })
            .collect();
        let grid = PostGrid::new(&posts, 0.1);
        for _ in 0..200 {
            let point = DVec2::new(stream.uniform() * 5.0 - 2.5, stream.uniform() * 4.0 - 0.5);
            let radius = 0.3 * stream.uniform();
            let mut found = Vec::new();
            grid.near(point, radius, |k| found.push(k));
            for (k, p) in posts.iter().enumerate() {
                if p.centre.distance(point) <= radius {
                    assert!(found.contains(&k), "post {k} near {point:?} missed");
                }
            }
            let mut sorted = found.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), found.len(), "each post once");
        }
    }

    #[test]
    fn a_wide_spread_gets_larger_cells_and_no_posts_is_fine() {
        let far = [
            Post {
                centre: DVec2::new(-90.0, -90.0),
                radius: 0.02,
            },
            Post {
                centre: DVec2::new(90.0, 90.0),
                radius: 0.02,
            },
        ];
        let grid = PostGrid::new(&far, 0.01);
        assert!(grid.nx * grid.nz <= 4 * MAX_CELLS);
        let mut found = Vec::new();
        grid.near(DVec2::new(90.0, 90.0), 0.1, |k| found.push(k));
        assert_eq!(found, vec![1]);
        let empty = PostGrid::new(&[], 0.1);
        empty.near(DVec2::ZERO, 1.0, |_| panic!("no posts"));
    }
}
