//! Oriented rectangles and the two queries the model needs: signed distance with a contact
//! normal (for stall checks) and plain distance (for touch sensors).
//!
//! These are done here in f64 by separating axes rather than by parry: parry's f32
//! cuboid–cuboid contact was seen to miss a 0.006-inch overlap between a slightly rotated block
//! and the long table-edge slab when the block was the first shape, which would let the stall
//! guard pass a block through the edge.

use rapier2d::math::{Pose, Vector};

/// An oriented rectangle, inches and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Obb {
    /// Centre.
    pub c: [f64; 2],
    /// Half extents in the rectangle's own frame.
    pub half: [f64; 2],
    /// Rotation, radians anticlockwise.
    pub angle: f64,
}

/// How far ahead (inches) signed-distance queries look; beyond this two shapes are "apart".
const PREDICTION: f32 = 0.05;

impl Obb {
    pub(crate) fn axis(c: [f64; 2], half: [f64; 2]) -> Obb {
        Obb {
            c,
            half,
            angle: 0.0,
        }
    }

    pub(crate) fn from_rect(min: [f64; 2], max: [f64; 2]) -> Obb {
        Obb::axis(
            [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0],
            [(max[0] - min[0]) / 2.0, (max[1] - min[1]) / 2.0],
        )
    }

    pub(crate) fn translated(&self, d: [f64; 2]) -> Obb {
        Obb {
            c: [self.c[0] + d[0], self.c[1] + d[1]],
            ..*self
        }
    }

    pub(crate) fn pose(&self) -> Pose {
        Pose::new(
            Vector::new(self.c[0] as f32, self.c[1] as f32),
            self.angle as f32,
        )
    }

    /// The rectangle's two unit axes.
    fn axes(&self) -> [[f64; 2]; 2] {
        let (s, c) = self.angle.sin_cos();
        [[c, s], [-s, c]]
    }

    /// Corners, anticlockwise.
    fn corners(&self) -> [[f64; 2]; 4] {
        let [u, v] = self.axes();
        let [hx, hy] = self.half;
        let p = |sx: f64, sy: f64| {
            [
                self.c[0] + sx * hx * u[0] + sy * hy * v[0],
                self.c[1] + sx * hx * u[1] + sy * hy * v[1],
            ]
        };
        [p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)]
    }

    /// Half extents of the world-axis bounding box.
    pub(crate) fn aabb_half(&self) -> [f64; 2] {
        if self.angle == 0.0 {
            return self.half;
        }
        let (s, c) = self.angle.sin_cos();
        let (s, c) = (s.abs(), c.abs());
        [
            c * self.half[0] + s * self.half[1],
            s * self.half[0] + c * self.half[1],
        ]
    }

    /// True if the bounding boxes, each grown by `margin`, overlap.
    pub(crate) fn near(&self, other: &Obb, margin: f64) -> bool {
        let a = self.aabb_half();
        let b = other.aabb_half();
        (self.c[0] - other.c[0]).abs() <= a[0] + b[0] + margin
            && (self.c[1] - other.c[1]).abs() <= a[1] + b[1] + margin
    }

    /// Signed distance (negative when overlapping: minus the penetration depth) and the unit
    /// normal pointing from `self` towards `other`; `None` when further apart than the
    /// look-ahead.
    pub(crate) fn contact(&self, other: &Obb) -> Option<(f64, [f64; 2])> {
        if !self.near(other, f64::from(PREDICTION)) {
            return None;
        }
        let (ca, cb) = (self.corners(), other.corners());
        let mut best: Option<(f64, [f64; 2])> = None;
        let between = [other.c[0] - self.c[0], other.c[1] - self.c[1]];
        for axis in self.axes().into_iter().chain(other.axes()) {
            let proj = |pts: &[[f64; 2]; 4]| {
                let mut lo = f64::INFINITY;
                let mut hi = f64::NEG_INFINITY;
                for p in pts {
                    let d = p[0] * axis[0] + p[1] * axis[1];
                    lo = lo.min(d);
                    hi = hi.max(d);
                }
                (lo, hi)
            };
            let (a0, a1) = proj(&ca);
            let (b0, b1) = proj(&cb);
            let overlap = a1.min(b1) - a0.max(b0);
            if overlap < 0.0 {
                // Separated: the exact distance is between a corner and an edge.
                let (d, n) = separation(&ca, &cb);
                return (d <= f64::from(PREDICTION)).then_some((d, n));
            }
            let sign = if between[0] * axis[0] + between[1] * axis[1] >= 0.0 {
                1.0
            } else {
                -1.0
            };
            if best.is_none_or(|(o, _)| overlap < o) {
                best = Some((overlap, [axis[0] * sign, axis[1] * sign]));
            }
        }
        best.map(|(o, n)| (-o, n))
    }

    /// Signed distance, or `f64::INFINITY` when further apart than the look-ahead.
    pub(crate) fn signed_distance(&self, other: &Obb) -> f64 {
        self.contact(other).map_or(f64::INFINITY, |c| c.0)
    }

    /// Distance between the shapes (0 when touching or overlapping).
    pub(crate) fn distance(&self, other: &Obb) -> f64 {
        self.contact(other).map_or(f64::INFINITY, |c| c.0.max(0.0))
    }
}

/// Distance and unit direction (from `a` to `b`) between two separated convex quadrilaterals:
/// the least corner-to-edge distance either way.
fn separation(a: &[[f64; 2]; 4], b: &[[f64; 2]; 4]) -> (f64, [f64; 2]) {
    let mut best = (f64::INFINITY, [0.0, 0.0]);
    for (pts, edges, flip) in [(a, b, -1.0), (b, a, 1.0)] {
        for p in pts {
            for k in 0..4 {
                let (s, e) = (edges[k], edges[(k + 1) % 4]);
                let q = closest_on_segment(*p, s, e);
                let d = [p[0] - q[0], p[1] - q[1]];
                let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
                if len < best.0 {
                    let n = if len > 0.0 {
                        [flip * d[0] / len, flip * d[1] / len]
                    } else {
                        [0.0, 0.0]
                    };
                    best = (len, n);
                }
            }
        }
    }
    best
}

fn closest_on_segment(p: [f64; 2], s: [f64; 2], e: [f64; 2]) -> [f64; 2] {
    let d = [e[0] - s[0], e[1] - s[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    if len2 == 0.0 {
        return s;
    }
    let t = (((p[0] - s[0]) * d[0] + (p[1] - s[1]) * d[1]) / len2).clamp(0.0, 1.0);
    [s[0] + t * d[0], s[1] + t * d[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlap_depth_and_normal_for_axis_boxes() {
        let a = Obb::axis([0.0, 0.0], [1.0, 1.0]);
        let b = Obb::axis([1.9, 0.5], [1.0, 1.0]);
        let (d, n) = a.contact(&b).unwrap();
        assert!((d + 0.1).abs() < 1e-12 && n == [1.0, 0.0]);
        let (d, n) = b.contact(&a).unwrap();
        assert!((d + 0.1).abs() < 1e-12 && n == [-1.0, 0.0]);
    }

    #[test]
    fn corner_to_corner_distance_is_euclidean() {
        let a = Obb::axis([0.0, 0.0], [0.5, 0.5]);
        let b = Obb::axis([1.03, 1.04], [0.5, 0.5]);
        assert!((a.distance(&b) - 0.05).abs() < 1e-12);
    }

    /// The case parry got wrong: a block rotated 0.6° whose corner is 0.0063 in into the long
    /// table-edge slab reads the same depth whichever shape comes first.
    #[test]
    fn a_rotated_block_in_a_long_slab_reads_its_depth_both_ways() {
        let b = Obb {
            c: [0.3726145625114441, 2.0014078617095947],
            half: [0.375, 0.375],
            angle: (-0.6057469058476581f64).to_radians(),
        };
        let e = Obb::from_rect([-1.0, -1.0], [0.0, 16.0]);
        let depth = 0.375 * (b.angle.cos() + b.angle.sin().abs()) - b.c[0];
        assert!((b.signed_distance(&e) + depth).abs() < 1e-12);
        assert!((e.signed_distance(&b) + depth).abs() < 1e-12);
    }
}
