//! The adaptive quadtree over the cylindrical square of directions that guides path sampling
//! (Müller, Gross, Novák 2017, "Practical Path Guiding for Efficient Light-Transport
//! Simulation", §3.3–3.4 and Alg. 1).
//!
//! A node covers a dyadic square of [0,1)² (the root all of it) and stores the flux recorded in
//! it; an interior node has four children that split its square at the midpoint. The tree is
//! trained from one iteration's records and refined for the next: a node is subdivided while its
//! share of the total flux exceeds ρ (the paper's ρ = 0.01), and merged back into a leaf when it
//! no longer does. Sampling descends from the root choosing children in proportion to their flux
//! and is uniform inside the leaf reached, so the density is piecewise constant over the leaves:
//!
//! pdf_square(p) = Π over the path to p's leaf of 4·Φ(child)/Σ Φ(siblings),
//! pdf(ω) = pdf_square(p(ω)) / 4π (per steradian, [`CYLINDRICAL_JACOBIAN`]).
//!
//! A tree whose flux is all zero (untrained) is uniform: 1/(4π) sr⁻¹.

use super::cylindrical::{CYLINDRICAL_JACOBIAN, direction_to_square, square_to_direction};
use super::flux_sum::FluxSum;
use core::fmt;
use glam::{Vec2, Vec3};

/// The paper's subdivision threshold: a node is split while it holds more than 1 % of the flux.
pub const DEFAULT_RHO: f32 = 0.01;
/// The paper's (and reference implementation's) depth limit: leaves of side 2⁻²⁰.
pub const DEFAULT_MAX_DEPTH: u32 = 20;

/// The largest f32 below 1, where rescaled uniforms are clamped.
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;

/// How [`Quadtree::refined`] grows the next iteration's structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefineParams {
    /// Subdivide a node while its fraction of the root's flux exceeds ρ (in (0, 1]).
    pub rho: f32,
    /// No node deeper than this (the root is depth 0); at most 22 (f32 square coordinates).
    pub max_depth: u32,
    /// Refuse to build a tree of more nodes than this.
    pub max_nodes: usize,
}

impl Default for RefineParams {
    fn default() -> Self {
        Self {
            rho: DEFAULT_RHO,
            max_depth: DEFAULT_MAX_DEPTH,
            max_nodes: 1 << 20,
        }
    }
}

/// Why a quadtree cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum QuadtreeError {
    /// ρ is not in (0, 1] or the depth limit exceeds what f32 coordinates resolve.
    BadParams(RefineParams),
    /// The refined tree would need more nodes than the cap allows.
    NodeCap {
        /// The cap that was reached.
        max_nodes: usize,
    },
    /// Per-node flux sums of the wrong length for this tree.
    SumsLength {
        /// The tree's node count.
        expected: usize,
        /// The length given.
        got: usize,
    },
}

impl fmt::Display for QuadtreeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadParams(p) => write!(
                f,
                "quadtree refinement needs 0 < rho <= 1 and max_depth <= 22 (got rho = {}, \
                 max_depth = {})",
                p.rho, p.max_depth
            ),
            Self::NodeCap { max_nodes } => {
                write!(
                    f,
                    "the refined quadtree would exceed its cap of {max_nodes} nodes"
                )
            }
            Self::SumsLength { expected, got } => write!(
                f,
                "flux sums for a quadtree of {expected} nodes have length {got}"
            ),
        }
    }
}

impl std::error::Error for QuadtreeError {}

/// A direction drawn from a [`Quadtree`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuideSample {
    /// The unit direction (in the frame the tree was trained in: world space for guiding).
    pub wi: Vec3,
    /// Its density per steradian: that of the leaf it was drawn in. [`Quadtree::pdf`] of `wi`
    /// is that of the leaf `wi` maps back to, the same except in a band of f32 rounding of the
    /// direction map (~1e-7 of the square) along leaf edges, which matters only for leaves
    /// near the depth limit (side 2⁻²⁰ ≈ 1e-6).
    pub pdf: f32,
}

/// The quadtree, as flat node arrays (structure of arrays).
///
/// Invariants: node 0 is the root; `first_child[n]` is 0 for a leaf, else the index of the
/// first of n's four children, which are contiguous and ordered by quadrant q = ix + 2·iy
/// (ix = 1 for the half of larger p.x, iy for larger p.y), and which come after n (so a reverse
/// sweep visits children before parents). `flux[n]` ≥ 0 is the flux recorded in n's square, an
/// interior node's being the sum of its children's (up to f32 rounding of the exact sum).
#[derive(Clone, Debug, PartialEq)]
pub struct Quadtree {
    first_child: Vec<u32>,
    flux: Vec<f32>,
}

impl Default for Quadtree {
    fn default() -> Self {
        Self::uniform()
    }
}

/// The density factor of choosing `child` among the four children with flux `f`, per unit area
/// of the parent's square: 4·f[child]/Σf, or 1 when the children hold no flux (uniform). The one
/// formula [`Quadtree::sample`] and [`Quadtree::pdf_square`] both multiply along their path.
#[inline(always)]
fn child_density(f: [f32; 4], child: usize) -> f32 {
    let total = (f[0] + f[1]) + (f[2] + f[3]);
    if total > 0.0 {
        4.0 * f[child] / total
    } else {
        1.0
    }
}

/// The probability of the half with ix = 0 (p.x below the midpoint) among flux `f`, and of
/// iy = 0 within each column; 1/2 where the flux is zero. Their products are the discrete child
/// probabilities child_density/4.
#[inline(always)]
fn split_probabilities(f: [f32; 4]) -> (f32, [f32; 2]) {
    let half = |a: f32, b: f32| if a + b > 0.0 { a / (a + b) } else { 0.5 };
    (
        half(f[0] + f[2], f[1] + f[3]),
        [half(f[0], f[2]), half(f[1], f[3])],
    )
}

/// Choose the branch of probability `p` for uniform `u` (in [0,1)) and rescale `u` to [0,1)
/// within the chosen branch: (0, u/p) if u < p, else (1, (u − p)/(1 − p)).
#[inline(always)]
fn choose(u: f32, p: f32) -> (usize, f32) {
    if u < p {
        (0, (u / p).min(ONE_MINUS_EPS))
    } else {
        (1, ((u - p) / (1.0 - p)).clamp(0.0, ONE_MINUS_EPS))
    }
}

impl Quadtree {
    /// The untrained tree: a single leaf with no flux, the uniform density 1/(4π) sr⁻¹.
    pub fn uniform() -> Self {
        Self {
            first_child: vec![0],
            flux: vec![0.0],
        }
    }

    /// Number of nodes (interior and leaves).
    #[inline]
    pub fn node_count(&self) -> usize {
        self.first_child.len()
    }

    /// Number of leaves (3·interior + 1).
    pub fn leaf_count(&self) -> usize {
        self.first_child.iter().filter(|&&c| c == 0).count()
    }

    /// Whether node `n` is a leaf.
    #[inline]
    pub fn is_leaf(&self, n: usize) -> bool {
        self.first_child[n] == 0
    }

    /// The index of node `n`'s first child (children are contiguous), or `None` for a leaf.
    #[inline]
    pub fn first_child(&self, n: usize) -> Option<usize> {
        match self.first_child[n] {
            0 => None,
            c => Some(c as usize),
        }
    }

    /// The flux recorded in node `n`'s square.
    #[inline]
    pub fn flux(&self, n: usize) -> f32 {
        self.flux[n]
    }

    /// The total flux (the root's).
    #[inline]
    pub fn total_flux(&self) -> f32 {
        self.flux[0]
    }

    /// The depth of the deepest leaf (0 for a single leaf).
    pub fn depth(&self) -> u32 {
        let mut depth = vec![0u32; self.node_count()];
        let mut deepest = 0;
        for n in 0..self.node_count() {
            if let Some(c) = self.first_child(n) {
                let d = depth[n] + 1;
                depth[c..c + 4].fill(d);
                deepest = deepest.max(d);
            }
        }
        deepest
    }

    #[inline(always)]
    fn children_flux(&self, first: usize) -> [f32; 4] {
        [
            self.flux[first],
            self.flux[first + 1],
            self.flux[first + 2],
            self.flux[first + 3],
        ]
    }

    /// The leaf whose square contains `p` ∈ \[0,1\]² (a coordinate of 1 belongs to the last
    /// square; NaN to the first).
    #[inline]
    pub fn leaf_at(&self, p: Vec2) -> usize {
        let mut n = 0;
        let mut p = p;
        while let Some(first) = self.first_child(n) {
            // Doubling and subtracting 1 is exact in f32: p stays the local coordinate.
            let ix = usize::from(p.x >= 0.5);
            let iy = usize::from(p.y >= 0.5);
            p = 2.0 * p - Vec2::new(ix as f32, iy as f32);
            n = first + ix + 2 * iy;
        }
        n
    }

    /// The leaf containing direction `w` (a non-finite `w` gives the leaf of its NaN-mapped
    /// point, deterministically).
    #[inline]
    pub fn leaf_of(&self, w: Vec3) -> usize {
        self.leaf_at(direction_to_square(w))
    }

    /// Density of [`Self::sample`]'s square point per unit area of \[0,1\]² at `p`.
    #[inline]
    pub fn pdf_square(&self, p: Vec2) -> f32 {
        let mut n = 0;
        let mut p = p;
        let mut pdf = 1.0;
        while let Some(first) = self.first_child(n) {
            let ix = usize::from(p.x >= 0.5);
            let iy = usize::from(p.y >= 0.5);
            p = 2.0 * p - Vec2::new(ix as f32, iy as f32);
            let q = ix + 2 * iy;
            pdf *= child_density(self.children_flux(first), q);
            n = first + q;
        }
        pdf
    }

    /// Density of [`Self::sample`] per steradian at the unit direction `w`: the square density
    /// over the map's constant Jacobian 4π. Zero for a non-finite `w`.
    #[inline]
    pub fn pdf(&self, w: Vec3) -> f32 {
        if !w.is_finite() {
            return 0.0;
        }
        self.pdf_square(direction_to_square(w)) / CYLINDRICAL_JACOBIAN
    }

    /// A point of the square drawn with density [`Self::pdf_square`] from `u` ∈ [0,1)², with
    /// that density. Each level consumes the uniforms' leading bits to choose a child (first the
    /// column by p.x, then the row within it) and rescales them; the leaf is sampled uniformly.
    #[inline]
    pub fn sample_square(&self, u: Vec2) -> (Vec2, f32) {
        let (mut n, mut u) = (0, u);
        let (mut origin, mut size, mut pdf) = (Vec2::ZERO, 1.0f32, 1.0f32);
        while let Some(first) = self.first_child(n) {
            let f = self.children_flux(first);
            let (p_x, p_y) = split_probabilities(f);
            let (ix, ux) = choose(u.x, p_x);
            let (iy, uy) = choose(u.y, p_y[ix]);
            u = Vec2::new(ux, uy);
            let q = ix + 2 * iy;
            pdf *= child_density(f, q);
            size *= 0.5;
            origin += size * Vec2::new(ix as f32, iy as f32);
            n = first + q;
        }
        // origin + size is exact (dyadic); the sum with size·u rounds to f32's resolution at
        // origin's magnitude, which at depth 20 is a few bits of the leaf: keep the point
        // inside the chosen leaf, below its upper edge.
        let end = origin + Vec2::splat(size);
        let p = (origin + size * u).min(Vec2::new(end.x.next_down(), end.y.next_down()));
        (p, pdf)
    }

    /// A direction drawn with density [`Self::pdf`] from `u` ∈ [0,1)².
    #[inline]
    pub fn sample(&self, u: Vec2) -> GuideSample {
        let (p, pdf_square) = self.sample_square(u);
        GuideSample {
            wi: square_to_direction(p),
            pdf: pdf_square / CYLINDRICAL_JACOBIAN,
        }
    }

    /// Add one record of `flux` arriving along `w` to `sums` (one entry per node of this tree,
    /// indexed by node; only leaves receive records). Returns false, recording nothing, for a
    /// negative or non-finite flux or direction.
    #[inline]
    pub fn record(&self, sums: &mut [FluxSum], w: Vec3, flux: f32) -> bool {
        match FluxSum::from_flux(flux) {
            Some(s) if w.is_finite() => {
                sums[self.leaf_of(w)] += s;
                true
            }
            _ => false,
        }
    }

    /// This tree's structure carrying the flux of `sums` (one exact sum per node, as
    /// [`Self::record`] fills it): each leaf gets its sum, each interior node the exact sum of
    /// its subtree's, then each is rounded to f32. The result samples in proportion to the
    /// recorded flux (the paper's tree trained on iteration k, sampled in iteration k + 1).
    pub fn trained(&self, sums: &[FluxSum]) -> Result<Self, QuadtreeError> {
        if sums.len() != self.node_count() {
            return Err(QuadtreeError::SumsLength {
                expected: self.node_count(),
                got: sums.len(),
            });
        }
        let mut exact = sums.to_vec();
        for n in (0..self.node_count()).rev() {
            if let Some(c) = self.first_child(n) {
                exact[n] = exact[c] + exact[c + 1] + exact[c + 2] + exact[c + 3];
            }
        }
        Ok(Self {
            first_child: self.first_child.clone(),
            flux: exact.iter().map(|s| s.to_f32()).collect(),
        })
    }

    /// The structure for the next iteration's records (all flux zero), refined from this tree's
    /// flux (Müller et al. 2017, §3.4): starting at the root, a node is subdivided when its
    /// fraction of the total flux exceeds ρ and its depth is below the limit. A node that was a
    /// leaf here passes a quarter of its flux to each new child (the density is uniform in a
    /// leaf), so a bright leaf is split as deep as its flux warrants in one step; a subtree
    /// whose fraction fell to ρ or below collapses into a leaf. An untrained tree (zero total)
    /// is refined as if its flux were uniform: fraction 4⁻ᵈ at depth d.
    ///
    /// Nodes are laid out depth-first in quadrant order, the same for the same input.
    pub fn refined(&self, params: RefineParams) -> Result<Self, QuadtreeError> {
        if !(params.rho > 0.0 && params.rho <= 1.0) || params.max_depth > 22 {
            return Err(QuadtreeError::BadParams(params));
        }
        let cap = params.max_nodes.min(u32::MAX as usize);
        let total = self.total_flux();
        let mut first_child = vec![0u32];
        // (new node, node of self it covers if self has one, its flux, its depth)
        let mut stack = vec![(0usize, Some(0usize), total, 0u32)];
        while let Some((new, old, flux, depth)) = stack.pop() {
            let fraction = if total > 0.0 {
                flux / total
            } else {
                0.25f32.powi(depth as i32)
            };
            if !(depth < params.max_depth && fraction > params.rho) {
                continue;
            }
            let first = first_child.len();
            if first + 4 > cap {
                return Err(QuadtreeError::NodeCap {
                    max_nodes: params.max_nodes,
                });
            }
            first_child[new] = first as u32;
            first_child.extend_from_slice(&[0; 4]);
            let old_first = old.and_then(|o| self.first_child(o));
            // Pushed in reverse so quadrant 0 is expanded first (depth-first, quadrant order).
            for q in (0..4).rev() {
                let (child_old, child_flux) = match old_first {
                    Some(c) => (Some(c + q), self.flux[c + q]),
                    None => (None, 0.25 * flux),
                };
                stack.push((first + q, child_old, child_flux, depth + 1));
            }
        }
        let flux = vec![0.0; first_child.len()];
        Ok(Self { first_child, flux })
    }

    /// The squares of the leaves as (node, origin, side), in node order (for tests and
    /// inspection).
    pub fn leaves(&self) -> Vec<(usize, Vec2, f32)> {
        let mut squares = vec![(Vec2::ZERO, 1.0f32); self.node_count()];
        let mut out = Vec::new();
        for n in 0..self.node_count() {
            let (origin, side) = squares[n];
            match self.first_child(n) {
                None => out.push((n, origin, side)),
                Some(c) => {
                    for q in 0..4 {
                        let offset = Vec2::new((q & 1) as f32, (q >> 1) as f32) * (0.5 * side);
                        squares[c + q] = (origin + offset, 0.5 * side);
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests;
