//! Fields of posts, for crossing heterogeneous terrain: lattices, several rows, and random
//! fields. Each is a recipe that [`crate::world::PostLayout`] turns into posts.
//!
//! Every field stands in front of the robot as a row does: centred on `x = 0`, its nearest
//! post centres at `z = 0`, extending toward `+z` (the robot's initial heading).
//!
//! Random fields are made by **random sequential adsorption** (RSA): discs are proposed at
//! uniformly random centres in the region, one after another, and each is kept if it keeps the
//! minimum gap to every disc kept before it, until the asked number is reached. For equal discs
//! RSA jams at an area fraction of about 0.547 (Feder 1980; Hinrichsen, Feder and Jøssang
//! 1986), less with a minimum gap `g` (about `0.547 (r / (r + g/2))^2`); well before that the
//! proposals are mostly refused, so fields are limited to [`MAX_RANDOM_FRACTION`].

use super::posts::Post;
use super::vector::distance;
use crate::stats::Stream;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The densest random field that may be asked for, as an area fraction: comfortably below
/// RSA's jamming limit (about 0.547 for equal discs with no gap).
pub const MAX_RANDOM_FRACTION: f64 = 0.45;

/// Proposals per post asked for before RSA gives up on reaching the count.
const PROPOSALS_PER_POST: usize = 2000;

/// The lattice's symmetry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LatticeKind {
    /// Square: every post has four nearest neighbours.
    Square,
    /// Triangular (hexagonal close-packed): six nearest neighbours; rows alternate by half a
    /// pitch.
    Triangular,
}

/// A lattice of equal posts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lattice {
    /// Square or triangular.
    pub symmetry: LatticeKind,
    /// Gap between the surfaces of nearest neighbours, m (centre to centre: `gap + 2 radius`).
    pub gap: f64,
    /// Radius of every post, m.
    pub radius: f64,
    /// The lattice turned by this angle about the field's centre, rad (positive toward `+x`
    /// from `+z`); at 0 its rows run along `x`, across the robot's heading.
    pub angle: f64,
    /// Rows, along the robot's heading.
    pub rows: usize,
    /// Posts per row.
    pub columns: usize,
}

/// Several rows of equal posts, one behind another.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rows {
    /// Number of rows.
    pub rows: usize,
    /// Posts per row.
    pub count: usize,
    /// Gap between neighbouring post surfaces within a row, m.
    pub gap: f64,
    /// Radius of every post, m.
    pub radius: f64,
    /// Distance between successive rows' centre lines, along `z`, m.
    pub spacing: f64,
    /// Sideways shift of every second row, m (half the pitch staggers them fully).
    pub stagger: f64,
}

/// How dense a random field is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Density {
    /// The posts' cross-sections' share of the region's area.
    AreaFraction(f64),
    /// Posts per square metre.
    PerSquareMetre(f64),
}

/// A random field of posts (random sequential adsorption; see the module's notes).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RandomField {
    /// How many posts: by area fraction or by number density.
    pub density: Density,
    /// Smallest post radius, m.
    pub radius_min: f64,
    /// Largest post radius, m (equal to `radius_min` for equal posts; otherwise each post's
    /// radius is uniform in between).
    pub radius_max: f64,
    /// Smallest gap between two posts' surfaces, m.
    pub min_gap: f64,
    /// Width of the region the centres fill, along `x`, m.
    pub width: f64,
    /// Depth of the region the centres fill, along `z`, m.
    pub depth: f64,
    /// Seed of the field's random numbers.
    pub seed: u64,
}

impl Lattice {
    /// The lattice of posts of `radius` (m) that covers `area_fraction` of its area, with
    /// enough rows and columns to fill `width` by `depth` (m), at `angle` (rad).
    pub fn with_fraction(
        symmetry: LatticeKind,
        area_fraction: f64,
        radius: f64,
        angle: f64,
        width: f64,
        depth: f64,
    ) -> Self {
        // Area per post: a^2 (square) or a^2 sqrt(3)/2 (triangular).
        let cell = std::f64::consts::PI * radius * radius / area_fraction.max(1e-12);
        let (pitch, row) = match symmetry {
            LatticeKind::Square => (cell.sqrt(), 1.0),
            LatticeKind::Triangular => {
                let a = (2.0 * cell / 3f64.sqrt()).sqrt();
                (a, 3f64.sqrt() / 2.0)
            }
        };
        let count = |extent: f64, step: f64| ((extent / step).floor() as usize + 1).clamp(1, 1000);
        Self {
            symmetry,
            gap: (pitch - 2.0 * radius).max(0.0),
            radius,
            angle,
            rows: count(depth, pitch * row),
            columns: count(width, pitch),
        }
    }

    /// Centre-to-centre distance of nearest neighbours, m.
    pub fn pitch(&self) -> f64 {
        self.gap + 2.0 * self.radius
    }

    /// Distance between successive rows' centre lines, m: the pitch (square) or
    /// `pitch sqrt(3)/2` (triangular).
    pub fn row_spacing(&self) -> f64 {
        match self.symmetry {
            LatticeKind::Square => self.pitch(),
            LatticeKind::Triangular => self.pitch() * 3f64.sqrt() / 2.0,
        }
    }

    /// The floor each post has to itself, m^2: pitch x row spacing.
    pub fn cell_area(&self) -> f64 {
        let a = self.pitch();
        match self.symmetry {
            LatticeKind::Square => a * a,
            LatticeKind::Triangular => a * a * 3f64.sqrt() / 2.0,
        }
    }

    /// The share of the floor the posts cover.
    pub fn area_fraction(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius / self.cell_area()
    }

    /// The lattice's posts.
    pub fn posts(&self) -> Vec<Post> {
        let a = self.pitch();
        let shift = match self.symmetry {
            LatticeKind::Square => 0.0,
            LatticeKind::Triangular => a / 2.0,
        };
        let (dx, dz) = (a, self.row_spacing());
        let raw: Vec<DVec2> = (0..self.rows)
            .flat_map(|j| {
                (0..self.columns).map(move |i| {
                    let offset = if j % 2 == 1 { shift } else { 0.0 };
                    DVec2::new(i as f64 * dx + offset, j as f64 * dz)
                })
            })
            .collect();
        let turn = DVec2::new(libm::cos(self.angle), libm::sin(self.angle));
        let centre = raw.iter().copied().sum::<DVec2>() / raw.len().max(1) as f64;
        // Turned about the centre; heading angles run from +z toward +x, so (x, z) turns
        // clockwise in the (x, z) plane.
        let turned: Vec<DVec2> = raw
            .iter()
            .map(|&p| {
                let d = p - centre;
                DVec2::new(d.x * turn.x + d.y * turn.y, -d.x * turn.y + d.y * turn.x)
            })
            .collect();
        place_in_front(&turned, |_| self.radius)
    }
}

impl Rows {
    /// Centre-to-centre distance of neighbours within a row, m.
    pub fn pitch(&self) -> f64 {
        self.gap + 2.0 * self.radius
    }

    /// The rows' posts, front row first.
    pub fn posts(&self) -> Vec<Post> {
        let pitch = self.pitch();
        let middle = (self.count as f64 - 1.0) / 2.0;
        let centres: Vec<DVec2> = (0..self.rows)
            .flat_map(|j| {
                let shift = if j % 2 == 1 { self.stagger } else { 0.0 };
                (0..self.count).map(move |i| {
                    DVec2::new((i as f64 - middle) * pitch + shift, j as f64 * self.spacing)
                })
            })
            .collect();
        centres
            .into_iter()
            .map(|centre| Post {
                centre,
                radius: self.radius,
            })
            .collect()
    }
}

impl RandomField {
    /// The region's area, m^2.
    pub fn area(&self) -> f64 {
        self.width * self.depth
    }

    /// The mean cross-section of one post, m^2 (radius uniform between the bounds).
    pub fn mean_post_area(&self) -> f64 {
        let (a, b) = (self.radius_min, self.radius_max);
        std::f64::consts::PI * (a * a + a * b + b * b) / 3.0
    }

    /// How many posts the density asks for.
    pub fn target_count(&self) -> usize {
        let n = match self.density {
            Density::AreaFraction(phi) => phi * self.area() / self.mean_post_area(),
            Density::PerSquareMetre(n) => n * self.area(),
        };
        if n.is_finite() && n > 0.0 {
            n.round() as usize
        } else {
            0
        }
    }

    /// The area fraction the density asks for.
    pub fn asked_fraction(&self) -> f64 {
        self.target_count() as f64 * self.mean_post_area() / self.area()
    }

    /// The field's posts, in the order they were placed: until their cross-sections cover the
    /// asked fraction (to within half a mean post; RSA favours the smaller posts of a range,
    /// so counting them would cover less) or, by number density, the asked number; or as many
    /// as random sequential adsorption placed before it gave up (see the module's notes).
    pub fn posts(&self) -> Vec<Post> {
        self.adsorb(false)
    }

    /// [`Self::posts`] on a floor that repeats the region across its edges (a periodic
    /// floor): no two posts closer than the gap across an edge either.
    pub fn periodic_posts(&self) -> Vec<Post> {
        self.adsorb(true)
    }

    /// Random sequential adsorption in the region, its edges joined if `periodic`.
    fn adsorb(&self, periodic: bool) -> Vec<Post> {
        let target = self.target_count();
        let goal = match self.density {
            Density::AreaFraction(phi) => phi * self.area() - self.mean_post_area() / 2.0,
            Density::PerSquareMetre(_) => f64::INFINITY,
        };
        let mut covered = 0.0;
        let mut stream = Stream::new(self.seed);
        let cells = Cells::new(self, periodic);
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        let mut posts: Vec<Post> = Vec::with_capacity(target);
        let mut proposals = 0;
        let enough = |n: usize, covered: f64| match self.density {
            Density::AreaFraction(_) => covered >= goal,
            Density::PerSquareMetre(_) => n >= target,
        };
        while !enough(posts.len(), covered) && proposals < PROPOSALS_PER_POST * target.max(1) {
            proposals += 1;
            let centre = DVec2::new(
                (stream.uniform() - 0.5) * self.width,
                stream.uniform() * self.depth,
            );
            let radius = if self.radius_max > self.radius_min {
                self.radius_min + (self.radius_max - self.radius_min) * stream.uniform()
            } else {
                self.radius_min
            };
            let key = cells.key(centre);
            let clear = cells.around(key).all(|near| {
                grid.get(&near).is_none_or(|near| {
                    near.iter().all(|&k| {
                        let other = &posts[k];
                        let image = other.centre + cells.image(centre - other.centre);
                        distance(centre, image) - radius - other.radius >= self.min_gap
                    })
                })
            });
            if clear {
                grid.entry(key).or_default().push(posts.len());
                posts.push(Post { centre, radius });
                covered += std::f64::consts::PI * radius * radius;
            }
        }
        posts
    }
}

/// The cells of a random field's search for the posts near a proposal: cells at least as wide
/// and deep as the reach between two posts' centres that can come too close (square off a
/// periodic floor); on one, a whole number of them across the region each way, counted round.
struct Cells {
    /// The cells' size, m.
    size: DVec2,
    /// On a periodic floor, the region's width and depth, m, and the cells across each.
    period: Option<(DVec2, (i64, i64))>,
}

impl Cells {
    fn new(field: &RandomField, periodic: bool) -> Self {
        let reach = (2.0 * field.radius_max + field.min_gap).max(1e-6);
        if !periodic {
            return Self {
                size: DVec2::splat(reach),
                period: None,
            };
        }
        let region = DVec2::new(field.width, field.depth);
        let across = |length: f64| ((length / reach).floor() as i64).max(1);
        let count = (across(region.x), across(region.y));
        Self {
            size: DVec2::new(region.x / count.0 as f64, region.y / count.1 as f64),
            period: Some((region, count)),
        }
    }

    /// The cell that holds `p`.
    fn key(&self, p: DVec2) -> (i64, i64) {
        match self.period {
            None => (
                (p.x / self.size.x).floor() as i64,
                (p.y / self.size.y).floor() as i64,
            ),
            Some((region, count)) => (
                (((p.x + region.x / 2.0) / self.size.x).floor() as i64).rem_euclid(count.0),
                ((p.y / self.size.y).floor() as i64).rem_euclid(count.1),
            ),
        }
    }

    /// The cell `key` and its eight neighbours (counted round a periodic floor).
    fn around(&self, (i, j): (i64, i64)) -> impl Iterator<Item = (i64, i64)> + '_ {
        let round = move |k: i64, n: Option<i64>| n.map_or(k, |n| k.rem_euclid(n));
        let counts = self.period.map(|(_, c)| c);
        (i - 1..=i + 1).flat_map(move |a| {
            (j - 1..=j + 1)
                .map(move |b| (round(a, counts.map(|c| c.0)), round(b, counts.map(|c| c.1))))
        })
    }

    /// What to add to a post's centre `d` m from a point to bring it to its image nearest
    /// that point: zero off a periodic floor.
    fn image(&self, d: DVec2) -> DVec2 {
        match self.period {
            None => DVec2::ZERO,
            Some((region, _)) => {
                region * DVec2::new((d.x / region.x).round(), (d.y / region.y).round())
            }
        }
    }
}

/// `centres` moved so that they are centred on `x = 0` and the nearest to the robot is at
/// `z = 0`, with the radius `radius(k)` each.
fn place_in_front(centres: &[DVec2], radius: impl Fn(usize) -> f64) -> Vec<Post> {
    if centres.is_empty() {
        return Vec::new();
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut front = f64::INFINITY;
    for c in centres {
        lo = lo.min(c.x);
        hi = hi.max(c.x);
        front = front.min(c.y);
    }
    let shift = DVec2::new(-(lo + hi) / 2.0, -front);
    centres
        .iter()
        .enumerate()
        .map(|(k, &c)| Post {
            centre: c + shift,
            radius: radius(k),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_two_overlap(posts: &[Post], min_gap: f64) -> bool {
        posts.iter().enumerate().all(|(i, a)| {
            posts[i + 1..]
                .iter()
                .all(|b| a.centre.distance(b.centre) - a.radius - b.radius >= min_gap - 1e-12)
        })
    }

    #[test]
    fn a_square_lattice_has_its_pitch_and_stands_in_front() {
        let lattice = Lattice {
            symmetry: LatticeKind::Square,
            gap: 0.10,
            radius: 0.02,
            angle: 0.0,
            rows: 4,
            columns: 5,
        };
        let posts = lattice.posts();
        assert_eq!(posts.len(), 20);
        let front = posts
            .iter()
            .map(|p| p.centre.y)
            .fold(f64::INFINITY, f64::min);
        assert!(front.abs() < 1e-12, "front row at z = 0: {front}");
        let mean_x = posts.iter().map(|p| p.centre.x).sum::<f64>() / 20.0;
        assert!(mean_x.abs() < 1e-12);
        // Every post's nearest neighbour is one pitch away.
        for p in &posts {
            let nearest = posts
                .iter()
                .filter(|q| *q != p)
                .map(|q| q.centre.distance(p.centre))
                .fold(f64::INFINITY, f64::min);
            assert!((nearest - 0.14).abs() < 1e-12, "{nearest}");
        }
        assert!(no_two_overlap(&posts, 0.10));
    }

    #[test]
    fn a_triangular_lattice_has_six_neighbours_inside() {
        let lattice = Lattice {
            symmetry: LatticeKind::Triangular,
            gap: 0.05,
            radius: 0.0225,
            angle: 0.3,
            rows: 7,
            columns: 7,
        };
        let posts = lattice.posts();
        let pitch = lattice.pitch();
        let most = posts
            .iter()
            .map(|p| {
                posts
                    .iter()
                    .filter(|q| (q.centre.distance(p.centre) - pitch).abs() < 1e-9)
                    .count()
            })
            .max();
        assert_eq!(most, Some(6));
        assert!(no_two_overlap(&posts, 0.05));
    }

    #[test]
    fn staggered_rows_shift_every_second_row() {
        let rows = Rows {
            rows: 3,
            count: 5,
            gap: 0.069,
            radius: 0.0225,
            spacing: 0.3,
            stagger: 0.05,
        };
        let posts = rows.posts();
        assert_eq!(posts.len(), 15);
        assert!((posts[5].centre.x - posts[0].centre.x - 0.05).abs() < 1e-12);
        assert!((posts[10].centre.x - posts[0].centre.x).abs() < 1e-12);
        assert!((posts[10].centre.y - 0.6).abs() < 1e-12);
    }

    #[test]
    fn a_random_field_has_the_asked_fraction_and_no_overlap() {
        for (fraction, radii, gap) in [
            (0.05, (0.0225, 0.0225), 0.0),
            (0.2, (0.01, 0.03), 0.02),
            (0.4, (0.0225, 0.0225), 0.0),
        ] {
            let field = RandomField {
                density: Density::AreaFraction(fraction),
                radius_min: radii.0,
                radius_max: radii.1,
                min_gap: gap,
                width: 0.4,
                depth: 3.0,
                seed: 7,
            };
            let posts = field.posts();
            if radii.0 == radii.1 {
                assert_eq!(posts.len(), field.target_count(), "{fraction}: all placed");
            }
            let covered: f64 = posts
                .iter()
                .map(|p| std::f64::consts::PI * p.radius * p.radius)
                .sum::<f64>()
                / field.area();
            // To within one post.
            let tolerance = std::f64::consts::PI * radii.1 * radii.1 / (fraction * field.area());
            assert!(
                (covered / fraction - 1.0).abs() < tolerance,
                "{fraction}: covered {covered}"
            );
            assert!(no_two_overlap(&posts, gap), "{fraction}");
            assert!(
                posts
                    .iter()
                    .all(|p| p.centre.x.abs() <= 0.2 && (0.0..=3.0).contains(&p.centre.y))
            );
            assert_eq!(posts, field.posts(), "the seed fixes the field");
        }
    }

    #[test]
    fn a_periodic_field_keeps_its_gap_across_the_edges() {
        let field = RandomField {
            density: Density::AreaFraction(0.05),
            radius_min: 0.03,
            radius_max: 0.03,
            min_gap: 0.1,
            width: 1.2,
            depth: 1.0,
            seed: 3,
        };
        let posts = field.periodic_posts();
        assert_eq!(posts.len(), field.target_count());
        let region = DVec2::new(field.width, field.depth);
        let nearest_image = |a: DVec2, b: DVec2| {
            let d = b - a;
            (d - region * (d / region).round()).length()
        };
        let gaps = posts.iter().enumerate().flat_map(|(i, a)| {
            posts[i + 1..]
                .iter()
                .map(move |b| nearest_image(a.centre, b.centre) - a.radius - b.radius)
        });
        assert!(gaps.fold(f64::INFINITY, f64::min) >= 0.1 - 1e-12);
        // The field off a periodic floor has posts that would be too close across an edge.
        let plain = field.posts();
        let across = plain.iter().enumerate().any(|(i, a)| {
            plain[i + 1..]
                .iter()
                .any(|b| nearest_image(a.centre, b.centre) - a.radius - b.radius < 0.1)
        });
        assert!(across, "this seed's plain field crowds its edges");
        assert!(
            posts
                .iter()
                .all(|p| p.centre.x.abs() <= 0.6 && (0.0..=1.0).contains(&p.centre.y))
        );
    }

    #[test]
    fn a_field_by_number_density_has_that_many_posts() {
        let field = RandomField {
            density: Density::PerSquareMetre(50.0),
            radius_min: 0.0225,
            radius_max: 0.0225,
            min_gap: 0.01,
            width: 1.0,
            depth: 2.0,
            seed: 1,
        };
        assert_eq!(field.posts().len(), 100);
    }
}
