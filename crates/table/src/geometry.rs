//! Oriented rectangles and the two queries the model needs: signed distance with a contact
//! normal (for stall checks) and plain distance (for touch sensors). parry does the work.

use rapier2d::math::{Pose, Vector};
use rapier2d::parry::query;
use rapier2d::parry::shape::Cuboid;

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

    fn shape(&self) -> Cuboid {
        // parry dislikes exactly flat boxes; a sensor strip is a ten-thousandth thick.
        Cuboid::new(Vector::new(
            self.half[0].max(1e-4) as f32,
            self.half[1].max(1e-4) as f32,
        ))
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

    /// Signed distance (negative when overlapping) and the unit normal pointing from `self`
    /// towards `other`; `None` when they are further apart than the query's look-ahead.
    pub(crate) fn contact(&self, other: &Obb) -> Option<(f64, [f64; 2])> {
        if !self.near(other, f64::from(PREDICTION)) {
            return None;
        }
        let c = query::contact(
            &self.pose(),
            &self.shape(),
            &other.pose(),
            &other.shape(),
            PREDICTION,
        )
        .ok()
        .flatten()?;
        Some((
            f64::from(c.dist),
            [f64::from(c.normal1.x), f64::from(c.normal1.y)],
        ))
    }

    /// Signed distance, or `f64::INFINITY` when further apart than the look-ahead.
    pub(crate) fn signed_distance(&self, other: &Obb) -> f64 {
        self.contact(other).map_or(f64::INFINITY, |c| c.0)
    }

    /// Distance between the shapes (0 when touching or overlapping).
    pub(crate) fn distance(&self, other: &Obb) -> f64 {
        query::distance(&self.pose(), &self.shape(), &other.pose(), &other.shape())
            .map_or(f64::INFINITY, |d| f64::from(d.distance))
    }
}
