//! The distributed tracer's settings for the direct light of area lights.

/// Which strategies sample the directions of the direct light (see [`DirectLight`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Strategy {
    /// Shadow rays toward points sampled on the lights alone.
    Light,
    /// Directions sampled from the BRDF alone (cosine lobe for ρ, Phong lobe for kₛ), which
    /// find the lights they hit.
    Brdf,
    /// Both, combined by multiple importance sampling with the power heuristic, where BRDF
    /// samples pay: where the lights cover half the cosine-weighted hemisphere of a mostly
    /// diffuse point, or a Phong
    /// lobe of exponent n is narrow against a light of solid angle Ω (n Ω ≥ 8π); light
    /// samples alone elsewhere (see [`DirectLight`]).
    #[default]
    Mis,
}

/// Which area light a shadow sample goes to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LightSelection {
    /// Every emitter gets the light samples: the cost grows with their number (the plain
    /// estimator, a reference).
    All,
    /// One emitter per sample, with probability proportional to its power (π L̄_e A), wherever
    /// the point is: cheap, but the light next to a point is rarely chosen among many.
    Power,
    /// One emitter per sample, chosen through the light tree (Conty Estevez and Kulla 2018)
    /// in proportion to an estimate of its unoccluded contribution at the shading point.
    #[default]
    Tree,
}

/// How a point on the chosen emitter is sampled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EmitterSampling {
    /// Uniformly by area, density r²/(A cos θ_y) in solid angle: unbounded next to the light.
    Area,
    /// Uniformly in the solid angle the emitter subtends (spherical triangles and
    /// rectangles, spheres by their cone), falling back to area sampling where that is too
    /// small for the f32 maps and to the receiver's cosine lobe where it fills nearly the
    /// hemisphere.
    SolidAngle,
    /// As `SolidAngle`, with the square first warped by the bilinear interpolation of the
    /// receiver's cosine toward the corners (pbrt-v4): a diffuse receiver under a uniform
    /// light is then nearly noise-free.
    #[default]
    Projected,
}

/// How the distributed tracer estimates the direct light of area lights: which strategies
/// sample directions, how a light sample chooses an emitter, and how it draws a point on it.
///
/// At a shading point x with normal n the direct light is
///
/// ```text
/// L_d(x, ω_o) = Σ_emitters ∫ f(ω_o, ω) L_e V cos θ_x dω,   f = ρ/π + kₛ (n + 2)/(2π) cosⁿ α,
/// ```
///
/// and two strategies sample ω:
///
/// - **light samples**: an emitter j chosen with probability P(j | x) ([`LightSelection`]),
///   then a direction toward it with density p_j(ω) ([`EmitterSampling`]), so
///   p_L(ω) = P(j | x) p_j(ω). By default j comes from a light tree (Conty Estevez and
///   Kulla 2018, "Importance Sampling of Many Lights with Adaptive Tree Splitting"): nodes
///   bound position, emission cone and power; leaves of up to 8 emitters at the root, 4 below,
///   choose in proportion to each emitter's exact unoccluded irradiance (Lambert's formula,
///   clipped to the receiver's horizon). The emitter the point lies on is never chosen (a
///   planar emitter cannot light its own points), and a handful of emitters is chosen
///   exactly in proportion to what each sends. The point on j is uniform in the solid angle
///   it subtends — spherical triangles (Arvo 1995, "Stratified Sampling of Spherical
///   Triangles"), spherical rectangles for two triangles of a mesh that form a rectangle
///   (Ureña, Fajardo and King 2013), spheres by their cone — warped first by the bilinear
///   interpolation of the receiver's cosine toward the corners (pbrt-v4), so that a diffuse
///   receiver under a uniform light is nearly noise-free and the weight f L_e cos θ/p stays
///   bounded next to the light. Where the f32 maps lose accuracy (solid angles below 10⁻⁶ sr
///   for triangles and 2·10⁻³ sr for rectangles: area sampling is as good there) or the
///   light fills nearly the hemisphere (above 6.1 and 6.2 sr: the receiver's cosine lobe,
///   kept where it hits the light), other densities take over (measured in
///   `strahl-sampling`'s `tests/spherical_accuracy.rs`);
/// - **BRDF samples**: ω from the lobes of f cos θ (the cosine lobe for ρ, the normalised
///   Phong lobe around the mirror direction for kₛ, chosen by their albedos), density p_B(ω);
///   the ray finds the nearest emitter through the light tree's boxes, and one shadow ray
///   checks that nothing is in between.
///
/// With K light samples and B BRDF samples the estimator (Veach and Guibas 1995, "Optimally
/// Combining Sampling Techniques for Monte Carlo Rendering") is
///
/// ```text
/// L_d ≈ (1/K) Σ_k w_L f L_e V cos θ / p_L + (1/B) Σ_b w_B f L_e V cos θ / p_B,
/// w_L = (K p_L)² / ((K p_L)² + (B p_B)²),   w_B = (B p_B)² / ((K p_L)² + (B p_B)²),
/// ```
///
/// the power heuristic, unbiased since w_L + w_B = 1 wherever either density is positive.
/// K is [`Distributed::light_samples`](crate::Distributed::light_samples) (per emitter with
/// [`LightSelection::All`]); [`Strategy::Mis`] adds B = K BRDF samples only where they pay,
/// a choice made per point (and per emitter) so the weights still add up: where the lights
/// cover half the cosine-weighted hemisphere or more of a mostly diffuse point (the diffuse
/// lobe carrying at least half the albedo; a room of lights, the furnace), and for
/// an emitter of solid angle Ω where a Phong lobe of exponent n is narrow against it,
/// n Ω ≥ 8π (the light samples' relative variance for the lobe, about n Ω/(4π) − 1, then
/// exceeds 1). Elsewhere — a diffuse point under a small light — BRDF samples were measured
/// to cost more than they gain. Mirror and glass stay ideal: their rays are traced by the
/// recursion and see emitters directly.
///
/// The light and BRDF samples of the eye rays' hits are stratified across the pixel's
/// samples ([`Distributed::stratified`](crate::Distributed::stratified)): each 2-D point goes
/// through the warps above, which are bijections with bounded distortion, so strata survive.
///
/// ```
/// use strahl_geometry::PrimitiveList;
/// use strahl_trace::{DirectLight, Distributed, EmitterSampling, LightSelection, Strategy};
///
/// let scene = strahl_scene::presets::cornell_box();
/// let scene = scene.clone().with_camera(scene.camera().with_resolution(8, 8)).unwrap();
/// let geometry = PrimitiveList::new(scene.primitives().0);
/// // The estimator before solid angles: every light, by area, light samples only.
/// let plain = DirectLight {
///     strategy: Strategy::Light,
///     selection: LightSelection::All,
///     sampling: EmitterSampling::Area,
/// };
/// let old = Distributed { direct: plain, ..Distributed::default() }.render(&scene, &geometry);
/// let new = Distributed::default().render(&scene, &geometry);
/// // The box's light is one rectangle, sampled by its spherical rectangle except from points
/// // that see it at grazing angles (less than 2·10⁻³ sr: by area).
/// let m = new.stats.drawn.light_methods;
/// assert!(m.spherical_rectangle > 10 * m.area);
/// assert_eq!(old.stats.drawn.light_methods.spherical_rectangle, 0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DirectLight {
    /// Light samples, BRDF samples, or both.
    pub strategy: Strategy,
    /// Which emitter a light sample goes to.
    pub selection: LightSelection,
    /// How a point on it is drawn.
    pub sampling: EmitterSampling,
}
