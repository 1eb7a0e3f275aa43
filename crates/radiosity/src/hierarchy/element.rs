//! The quadtree of one input polygon: elements, their subdivision, and the links each leaf
//! gathers over.

use glam::Vec3;

/// No parent, or no children.
pub(super) const NONE: u32 = u32::MAX;

/// An element: a planar triangle or convex quad, part of its tree's input polygon.
#[derive(Clone, Debug)]
pub(super) struct Element {
    /// Corners, counter-clockwise from the front; a triangle repeats its last.
    pub(super) verts: [Vec3; 4],
    pub(super) quad: bool,
    pub(super) area: f32,
    pub(super) centre: Vec3,
    pub(super) parent: u32,
    /// The first of four consecutive children, or [`NONE`] for a leaf.
    pub(super) children: u32,
    pub(super) level: u8,
}

impl Element {
    pub(super) fn new(verts: [Vec3; 4], quad: bool, parent: u32, level: u8) -> Self {
        let [a, b, c, d] = verts;
        let (t0, t1) = ((b - a).cross(c - a).length(), (c - a).cross(d - a).length());
        let (area, centre) = if quad {
            let area = 0.5 * (t0 + t1);
            let centre = if area > 0.0 {
                ((a + b + c) * t0 + (a + c + d) * t1) / (6.0 * area)
            } else {
                (a + b + c + d) / 4.0
            };
            (area, centre)
        } else {
            (0.5 * t0, (a + b + c) / 3.0)
        };
        Self {
            verts,
            quad,
            area,
            centre,
            parent,
            children: NONE,
            level,
        }
    }

    pub(super) fn polygon(&self) -> &[Vec3] {
        &self.verts[..if self.quad { 4 } else { 3 }]
    }

    pub(super) fn is_leaf(&self) -> bool {
        self.children == NONE
    }

    /// The four children's corners: a quad's at its edge midpoints and bilinear centre, a
    /// triangle's at its edge midpoints (the fourth child the middle one).
    pub(super) fn split(&self) -> [[Vec3; 4]; 4] {
        let [a, b, c, d] = self.verts;
        let mid = |p: Vec3, q: Vec3| 0.5 * (p + q);
        if self.quad {
            let (ab, bc, cd, da) = (mid(a, b), mid(b, c), mid(c, d), mid(d, a));
            let m = 0.25 * (a + b + c + d);
            [
                [a, ab, m, da],
                [ab, b, bc, m],
                [m, bc, c, cd],
                [da, m, cd, d],
            ]
        } else {
            let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
            [
                [a, ab, ca, ca],
                [ab, b, bc, bc],
                [ca, bc, c, c],
                [ab, bc, ca, ca],
            ]
        }
    }
}

/// An element of any tree: `(tree, element)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(super) struct Id {
    pub(super) tree: u32,
    pub(super) element: u32,
}

impl Id {
    pub(super) fn packed(self) -> u64 {
        (u64::from(self.tree) << 32) | u64::from(self.element)
    }
}

/// A link: the receiving leaf gathers `f · B` from `source`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Link {
    pub(super) source: Id,
    /// The form factor from the receiver to the source, visibility included.
    pub(super) f: f32,
    /// How much the unoccluded point form factor to the source varies over the receiver
    /// (the whole unoccluded factor where the link is partly occluded).
    pub(super) spread: f32,
    /// Whether some but not all of the visibility rays were blocked.
    pub(super) partial: bool,
    /// The visible fraction of the source, which `f` includes.
    pub(super) visible: f32,
    /// The shares of the factor that the source's four children take (their point factors
    /// from the receiver's centre, normalised), so that the link gathers `f Σ w_c B_c`; or
    /// [`NO_WEIGHTS`], to gather `f B_s`.
    pub(super) weights: [f32; 4],
}

/// A link that gathers its source's mean radiosity.
pub(super) const NO_WEIGHTS: [f32; 4] = [-1.0; 4];

impl Link {
    pub(super) fn weighted(&self) -> bool {
        self.weights[0] >= 0.0
    }
}

/// One input polygon's quadtree.
#[derive(Clone, Debug)]
pub(super) struct Tree {
    /// The object of the scene it belongs to.
    pub(super) object: u32,
    pub(super) normal: Vec3,
    pub(super) reflectance: Vec3,
    pub(super) emission: Vec3,
    /// Parents before their children.
    pub(super) elements: Vec<Element>,
    /// The radiosity of each element (of a parent: its children's area-weighted mean).
    pub(super) radiosity: Vec<Vec3>,
    /// The links of each leaf (empty for a parent).
    pub(super) links: Vec<Vec<Link>>,
}

impl Tree {
    /// Splits leaf `e` into four; its links stay with it for the caller to hand down. Returns
    /// the first child.
    pub(super) fn subdivide(&mut self, e: u32) -> u32 {
        let parent = &self.elements[e as usize];
        let (quad, level) = (parent.quad, parent.level + 1);
        let first = self.elements.len() as u32;
        let b = self.radiosity[e as usize];
        for verts in parent.split() {
            self.elements.push(Element::new(verts, quad, e, level));
            self.radiosity.push(b);
            self.links.push(Vec::new());
        }
        self.elements[e as usize].children = first;
        first
    }

    pub(super) fn leaves(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.elements.len() as u32).filter(|&e| self.elements[e as usize].is_leaf())
    }
}
