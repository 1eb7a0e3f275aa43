//! The ray tree of one pixel sample: every ray the recursion spawned, with its weight, what it
//! returned and why it stopped (Whitted 1980, Fig. 2).

use std::fmt::Write as _;

use glam::Vec3;

/// The kind of a ray in the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RayKind {
    /// The eye ray.
    Primary,
    /// Toward a light.
    Shadow,
    /// Ideal reflection.
    Reflection,
    /// Ideal refraction.
    Refraction,
}

impl RayKind {
    /// A lower-case name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Primary => "primary",
            Self::Shadow => "shadow",
            Self::Reflection => "reflection",
            Self::Refraction => "refraction",
        }
    }
}

/// How a ray of the tree ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stop {
    /// It hit a surface and was shaded (its children are the rays it spawned).
    Hit,
    /// It hit nothing: the background.
    NoHit,
    /// A shadow ray: the light was visible.
    Visible,
    /// A shadow ray: something blocked the light.
    Blocked,
    /// Not traced: the maximum depth was reached.
    MaxDepth,
    /// Not traced: its weight was below the minimum weight.
    MinWeight,
}

impl Stop {
    /// A lower-case name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Hit => "hit",
            Self::NoHit => "no_hit",
            Self::Visible => "visible",
            Self::Blocked => "blocked",
            Self::MaxDepth => "max_depth",
            Self::MinWeight => "min_weight",
        }
    }
}

/// One ray of the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct RayNode {
    /// What kind of ray.
    pub kind: RayKind,
    /// Depth in the tree (the eye ray is 0).
    pub depth: u32,
    /// The parent's index in [`RayTree::nodes`] (`None` for the eye ray).
    pub parent: Option<usize>,
    /// Where it starts.
    pub origin: Vec3,
    /// Its direction.
    pub direction: Vec3,
    /// The point it hit (or, for a shadow ray, its end), if any.
    pub hit: Option<Vec3>,
    /// The object it hit, if any.
    pub object: Option<String>,
    /// The product of the coefficients along its path (per channel).
    pub weight: Vec3,
    /// The radiance it brought back, before its own weight is applied.
    pub radiance: Vec3,
    /// Its contribution to the pixel sample: `weight × radiance` (for shadow rays, the light's
    /// contribution through the local model, times the weight).
    pub contribution: Vec3,
    /// Why it stopped.
    pub stop: Stop,
}

/// The ray tree of one pixel sample, in the order the rays were spawned (depth first).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RayTree {
    /// The rays; `nodes[0]` is the eye ray.
    pub nodes: Vec<RayNode>,
}

fn v(x: Vec3) -> String {
    format!("[{}, {}, {}]", x.x, x.y, x.z)
}

fn json_str(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

impl RayTree {
    /// The children of node `i`.
    pub fn children(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.nodes
            .iter()
            .enumerate()
            .filter(move |(_, n)| n.parent == Some(i))
            .map(|(k, _)| k)
    }

    /// The tree as JSON: `{"nodes": [{"kind", "depth", "parent", "origin", "direction", "hit",
    /// "object", "weight", "radiance", "contribution", "stop"}, …]}`.
    #[must_use]
    pub fn to_json(&self) -> String {
        let mut s = String::from("{\"nodes\": [\n");
        for (i, n) in self.nodes.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {{\"id\": {i}, \"kind\": \"{}\", \"depth\": {}, \"parent\": {}, \"origin\": {}, \"direction\": {}, \"hit\": {}, \"object\": {}, \"weight\": {}, \"radiance\": {}, \"contribution\": {}, \"stop\": \"{}\"}}{}",
                n.kind.name(),
                n.depth,
                n.parent.map_or("null".into(), |p| p.to_string()),
                v(n.origin),
                v(n.direction),
                n.hit.map_or("null".into(), v),
                n.object.as_deref().map_or("null".into(), json_str),
                v(n.weight),
                v(n.radiance),
                v(n.contribution),
                n.stop.name(),
                if i + 1 < self.nodes.len() { "," } else { "" }
            );
        }
        s.push_str("]}\n");
        s
    }

    /// The tree as OBJ line segments (one object per ray kind), to open over the scene in
    /// any viewer; rays without a hit are drawn `far` units long.
    #[must_use]
    pub fn to_obj(&self, far: f32) -> String {
        let mut s = String::from("# strahl ray tree: one line per ray, grouped by kind\n");
        let mut k = 1;
        for kind in [
            RayKind::Primary,
            RayKind::Reflection,
            RayKind::Refraction,
            RayKind::Shadow,
        ] {
            let _ = writeln!(s, "o {}", kind.name());
            for n in self.nodes.iter().filter(|n| n.kind == kind) {
                let end = n
                    .hit
                    .unwrap_or(n.origin + n.direction.normalize_or_zero() * far);
                let _ = writeln!(
                    s,
                    "v {} {} {}\nv {} {} {}\nl {} {}",
                    n.origin.x,
                    n.origin.y,
                    n.origin.z,
                    end.x,
                    end.y,
                    end.z,
                    k,
                    k + 1
                );
                k += 2;
            }
        }
        s
    }
}
