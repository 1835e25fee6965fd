//! Russian-roulette survival policies.
//!
//! A path continues with probability q and, when it does, divides its throughput by q, so the
//! estimator stays unbiased for any q in (0, 1] (Arvo & Kirk 1990; pbrt-v4 §13.1.6). Each policy
//! is a pure function giving q. Where a policy says q = 1 it returns exactly 1 (no cap below 1).
//! Where it would say q ≤ 0 or NaN, q is raised to [`MIN_SURVIVAL`], so a path with non-zero
//! throughput always keeps a chance to survive and its weight 1/q stays bounded.

/// The smallest survival probability a policy returns: it bounds the weight 1/q at 1000.
pub const MIN_SURVIVAL: f32 = 1e-3;

/// How a path decides whether to continue after a bounce.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoulettePolicy {
    /// Never terminate by roulette: q = 1 (a hard maximum depth must end the path).
    Off,
    /// q = ρ, the albedo of the surface just hit (the lecture's choice).
    Reflectance,
    /// q = min(1, f·cos/pdf) of the direction already sampled (the lecture's fallback when ρ is
    /// unknown).
    SampledDirection,
    /// q = min(1, max component of the throughput) from `start_depth` on, 1 before it
    /// (pbrt-v4 and Mitsuba 3 style).
    Throughput {
        /// First depth (path segments so far) at which roulette applies.
        start_depth: u32,
    },
}

/// What a policy may look at when a path is at a vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RouletteInput {
    /// Albedo ρ of the surface at the vertex (its largest RGB component), in [0, 1].
    pub albedo: f32,
    /// f·cos/pdf of the sampled continuation direction (its largest RGB component).
    pub sampled_weight: f32,
    /// Largest RGB component of the path throughput after this bounce: β·f·cos/pdf, the
    /// sampled direction's weight included, before roulette's division by q (pbrt-v4 §13.4).
    pub throughput: f32,
    /// Path segments traced so far.
    pub depth: u32,
}

impl RoulettePolicy {
    /// The survival probability q ∈ [MIN_SURVIVAL, 1] at this vertex.
    ///
    /// Always inlined, and branch-free but for the `match` on the policy: a lane kernel that
    /// calls it with a policy constant over its loop keeps one arm, a select per lane.
    #[inline(always)]
    pub fn survival(&self, input: &RouletteInput) -> f32 {
        match *self {
            Self::Off => 1.0,
            Self::Reflectance => survival_from(input.albedo),
            Self::SampledDirection => survival_from(input.sampled_weight),
            Self::Throughput { start_depth } => {
                let q = survival_from(input.throughput);
                if input.depth >= start_depth { q } else { 1.0 }
            }
        }
    }
}

/// q = clamp(value, MIN_SURVIVAL, 1), with NaN as MIN_SURVIVAL. Selects only.
#[inline(always)]
pub fn survival_from(value: f32) -> f32 {
    if value >= 1.0 {
        1.0
    } else if value > MIN_SURVIVAL {
        value
    } else {
        MIN_SURVIVAL
    }
}

/// Whether a path with survival probability `q` continues, given a uniform `u` ∈ [0, 1).
/// q = 1 always continues.
#[inline]
pub fn survives(q: f32, u: f32) -> bool {
    u < q
}

#[cfg(test)]
mod tests;
