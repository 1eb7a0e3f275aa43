//! The distributed tracer's settings for the direct light of area lights.

/// Which strategies sample the directions of the direct light (see [`DirectLight`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Strategy {
    /// Shadow rays toward points sampled on the lights alone.
    Light,
    /// Directions sampled from the BRDF alone (cosine lobe for ρ, Phong lobe for kₛ), which
    /// find the lights they hit.
    ///
    /// f cos θ = (ρ/π + kₛ (n + 2)/(2π) cosⁿ α) cos θ is the sum of two lobes: the diffuse one,
    /// sampled exactly by the cosine-weighted hemisphere (p = cos θ/π), and the Phong one, sampled
    /// by the normalised cosⁿ lobe around the mirror direction r of the view direction,
    /// p = (n + 1)/(2π) cosⁿ α (the estimate kₛ (n + 2)/(n + 1) cos θ stays bounded). One lobe is
    /// chosen per sample with probability proportional to its albedo (the mean channel of ρ and
    /// of kₛ), and the density of the mixture is
    ///
    /// ```text
    /// p_B(ω) = P_d cos θ/π + (1 − P_d) (n + 1)/(2π) cosⁿ α   (θ < π/2, else 0).
    /// ```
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
    ///
    /// The light tree is a bounding volume hierarchy over the emitters that chooses one for a
    /// shadow sample in proportion to an estimate of its contribution, in O(log n), after Conty
    /// Estevez and Kulla, "Importance Sampling of Many Lights with Adaptive Tree Splitting" (HPG 2018),
    /// as in pbrt-v4's `BVHLightSampler` (§12.6.3).
    ///
    /// Each node bounds its emitters' positions (a box, and its bounding sphere of radius r),
    /// emission directions (a cone of normals, axis w and half-angle θ_o; Lambertian emitters
    /// spread over θ_e = π/2 beyond it) and power P = Σ L̄_e A (Φ/π, on the scale of an
    /// irradiance). Seen from a receiver x at distance d > r with normal n, with θ_b the
    /// half-angle the sphere subtends, θ_w the angle between w and the direction from the node to
    /// x, and θ_i the angle between n and the direction to the node, the importance
    ///
    /// ```text
    /// I = P / d² · cos θ′ · cos θ′ᵢ,   θ′ = max(0, θ_w − θ_o − θ_b),  θ′ᵢ = max(0, θ_i − θ_b)
    /// ```
    ///
    /// (0 where θ′ ≥ θ_e or θ′ᵢ ≥ π/2: no emitter of the node can reach x's lit side; P/r² for x
    /// inside the sphere) bounds what the node can send. From the root, a child is chosen with
    /// probability I_child / (I_left + I_right), the number u rescaled for the next choice; in a
    /// leaf (up to `LEAF_SIZE` emitters at the root, half as many below) an emitter is chosen
    /// in proportion to its exact unoccluded irradiance at x (`Emitter::importance`), so a
    /// scene of a handful of lights is sampled in proportion to what each sends. The probability
    /// of an emitter is the product of the choices on its path, so `LightTree::pmf` recomputes
    /// it for a direction that a BRDF sample found. The emitter that x lies on is given
    /// importance 0: a planar emitter cannot light its own points.
    ///
    /// The same boxes find the nearest emitter along a ray (`LightTree::intersect`), which is
    /// how a BRDF sample learns whether it reaches a light (then one shadow ray checks the way).
    #[default]
    Tree,
}

/// How a point on the chosen emitter is sampled. Emitters are triangles, rectangles (two
/// triangles of a mesh that form one) and spheres, each with its radiance.
///
/// A sample is a direction ω from the receiver x with its solid-angle density p(ω):
///
/// - **spherical** (triangle: Arvo 1995; rectangle: Ureña et al. 2013): p = 1/Ω, and with
///   [`EmitterSampling::Projected`] u is first warped by the bilinear interpolation of the
///   receiver's cosines toward the square's corners' images, p = bilinear(u)/Ω, so that a
///   diffuse receiver's estimate f L_e cos θ/p is nearly constant;
/// - **bilinear area** (rectangles with [`EmitterSampling::Projected`] whose solid angle
///   bound A/h² is at most 1 sr, h the distance to the light's plane): y = c + s e₀ + t e₁
///   with (s, t) drawn from the bilinear interpolation of the geometry term
///   G = cos θ_x cos θ_y / r² at the four corners (floored at 1 % of the largest),
///   p = bilinear(s, t) r²/(A |cos θ_y|): for a small or distant light G is nearly bilinear,
///   the estimate as flat as the spherical map's, and no inverse trigonometry is needed;
/// - **area** (where the spherical map's f32 error is too large, Ω below the map's
///   `MIN_SOLID_ANGLE`, or with [`EmitterSampling::Area`]): y uniform on the surface,
///   p = r²/(A |cos θ_y|);
/// - **cosine** (Ω above the map's `MAX_SOLID_ANGLE`: the light fills nearly the whole
///   hemisphere): ω from the receiver's cosine lobe, kept if it hits the emitter,
///   p = cos θ_x/π;
/// - **cone** (spheres, from outside): uniform in the cone of directions that hit it.
///
/// Which one applies is a function of (x, n) alone (`Emitter::prepare` decides it once per
/// receiver), so `Emitter::pdf_prepared` evaluates the density of any direction (a BRDF
/// sample that found the light) for multiple importance sampling.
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
    /// light is then nearly noise-free. A rectangle of solid angle bound A/h² ≤ 1 sr is
    /// sampled by area with the bilinear interpolation of the whole geometry term instead,
    /// as flat and cheaper.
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
/// let scene = scene.clone().with_resolution(8, 8).unwrap();
/// let geometry = PrimitiveList::new(scene.primitives().0);
/// // The estimator before solid angles: every light, by area, light samples only.
/// let plain = DirectLight {
///     strategy: Strategy::Light,
///     selection: LightSelection::All,
///     sampling: EmitterSampling::Area,
///   };
///   let old = Distributed { direct: plain, ..Distributed::default() }.render(&scene, &geometry);
///   let new = Distributed::default().render(&scene, &geometry);
///   // The box's light is one rectangle: from most points small (A/h² ≤ 1 sr) and sampled by
///   // area with the bilinear warp of the geometry term, from nearer ones by its spherical
///   // rectangle, and by area alone only at grazing angles (less than 2·10⁻³ sr).
///   let m = new.stats.drawn.light_methods;
///   assert!(m.bilinear_area + m.spherical_rectangle > 10 * m.area);
///   assert_eq!(old.stats.drawn.light_methods.spherical_rectangle, 0);
///   ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DirectLight {
    /// Light samples, BRDF samples, or both.
    pub strategy: Strategy,
    /// Which emitter a light sample goes to.
    pub selection: LightSelection,
    /// How a point on it is drawn.
    pub sampling: EmitterSampling,
}
