//! The estimators. Each maps one camera ray and a sampler to a radiance sample, and all are
//! unbiased for the same image under every [`Strategy`](crate::Strategy).

pub mod path_loop;
pub mod recursive_v0;
pub mod wavefront;

/// Which integrator renders.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum IntegratorKind {
    /// The lecture's recursive form with uniform hemisphere sampling.
    RecursiveV0,
    /// The lecture's loop form with throughput, NEE and MIS: the reference implementation.
    #[default]
    Loop,
    /// The same estimator as `Loop`, run a bounce at a time over a wave of paths in SoA
    /// columns ([`wavefront`]); bit-identical images.
    Wavefront,
}

impl IntegratorKind {
    /// The name the command line uses.
    pub fn name(self) -> &'static str {
        match self {
            Self::RecursiveV0 => "recursive-v0",
            Self::Loop => "loop",
            Self::Wavefront => "wavefront",
        }
    }
}
