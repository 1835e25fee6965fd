//! The kinds of deliberate estimator bug the negative-control tests inject (only with the
//! `fault-injection` feature): the data, below `strategy.rs` (whose `Strategy::fault` holds one)
//! and `fault.rs` (the hooks the hot paths call), so that neither imports the other's module.

/// Deliberate estimator bugs that negative-control tests inject to show that the statistical
/// tests catch them. Renders never set these.
#[cfg(feature = "fault-injection")]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Fault {
    /// The correct estimator.
    #[default]
    None,
    /// The light pdf leaves out the light's pick probability (in NEE and in MIS weights).
    OmitPickProbability,
    /// The non-delta samples of a material with a delta lobe beside a diffuse one (the smooth
    /// plastic) take the diffuse lobe's own density cosθi/π, leaving out the probability of
    /// choosing that lobe (in the continuation's weight and the MIS pdf it carries).
    OmitLobeSelection,
    /// The MIS weight of emission found by direction sampling takes the light technique's pick
    /// probability as uniform (1/n) while NEE picks by `light_select`: two selection modes
    /// mixed up, whose weights no longer sum to 1 unless the picks are uniform.
    UniformPickPmfInMis,
    /// A triangle light's density leaves out the probability A_t/A of picking the triangle
    /// within its light, where the triangle is sampled by solid angle (in NEE and in MIS
    /// weights): the density 1/Ω of the spherical triangle taken as the light's.
    OmitTrianglePick,
    /// A guided continuation draws its direction from the one-sample mixture of guide and
    /// BSDF but divides by the guide's density alone (in the weight and in the MIS pdf it
    /// carries), as if the guide had always been chosen.
    GuidePdfOnly,
    /// The environment map's density per steradian leaves out the 1/sin θ Jacobian of its
    /// latitude-longitude parameterisation (in NEE and in MIS weights): p_uv/2π² for
    /// p_uv/(2π² sin θ).
    EnvironmentWithoutJacobian,
}
