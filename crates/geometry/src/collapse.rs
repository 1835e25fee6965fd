//! [`WideCollapse`]: how obvhs's tree becomes Radiant's 8-wide tree.

/// How the tree obvhs builds is collapsed into Radiant's 8-wide nodes. Both collapses then
/// make every subtree of at most eight triangles one leaf (one 8-wide triangle test), and both
/// give the same hits; they differ in the tree's shape, so in speed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WideCollapse {
    /// Radiant's own collapse of obvhs's binary PLOC tree: each wide node opens the child of
    /// largest surface area until it has eight lanes, as Embree's wide builders do (Wald et al.
    /// 2014), then splits leaves into the lanes left over. Fewer and fuller nodes than
    /// `ObvhsCwbvh`, and the default because it traced faster (docs/benchmarks-history.md,
    /// "Own 8-wide collapse of the PLOC tree").
    #[default]
    LargestArea,
    /// obvhs's compressed wide BVH (its SAH-driven collapse, Ylitie et al. 2017, whose leaves
    /// hold one to three triangles), converted node for node.
    ObvhsCwbvh,
}

impl WideCollapse {
    /// Both collapses, the default first.
    pub const ALL: [WideCollapse; 2] = [Self::LargestArea, Self::ObvhsCwbvh];

    /// The collapse's name in snake case.
    pub fn name(self) -> &'static str {
        match self {
            Self::LargestArea => "largest_area",
            Self::ObvhsCwbvh => "obvhs_cwbvh",
        }
    }
}
