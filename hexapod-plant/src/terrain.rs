//! The ground: the plane z = 0 plus an optional box bump (Sec. 5.2, Fig. 20-21).

use nalgebra::Vector3;

/// A box bump on the ground, spanning `x` from −width/2 to width/2.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bump {
    /// Height, m (Sec. 5.2: 50 mm).
    pub height: f64,
    /// y of the leading edge (the face the robot meets first), m.
    pub start_y: f64,
    /// Extent along y, m.
    pub length: f64,
    /// Extent along x, m.
    pub width: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Terrain {
    pub bump: Option<Bump>,
}

/// Where a point is inside the ground: how deep, and the outward normal of the nearest
/// surface.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Penetration {
    /// Depth below the surface, m (> 0).
    pub depth: f64,
    /// Outward unit normal of the surface.
    pub normal: Vector3<f64>,
}

impl Terrain {
    /// Height of the surface at (x, y), m.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        match self.bump {
            Some(b) if b.contains_xy(x, y) => b.height,
            _ => 0.0,
        }
    }

    /// The penetration of point `p` into the ground, or `None` when it is above it.
    pub fn penetration(&self, p: &Vector3<f64>) -> Option<Penetration> {
        if let Some(b) = self.bump
            && b.contains_xy(p.x, p.y)
            && p.z < b.height
        {
            // Inside the box: leave through the nearest face, the top or a side face. A
            // point below the plane too (a foot standing next to the bump that slides under
            // its footprint) also leaves sideways when a side is nearer: through the top it
            // would be pushed up by the whole bump height at once.
            let mut best = (b.height - p.z, Vector3::z());
            let faces = [
                (p.y - b.start_y, -Vector3::y()),
                (b.start_y + b.length - p.y, Vector3::y()),
                (p.x + 0.5 * b.width, -Vector3::x()),
                (0.5 * b.width - p.x, Vector3::x()),
            ];
            for f in faces {
                if f.0 < best.0 {
                    best = f;
                }
            }
            return Some(Penetration { depth: best.0, normal: best.1 });
        }
        (p.z < 0.0).then(|| Penetration { depth: -p.z, normal: Vector3::z() })
    }
}

impl Terrain {
    /// Like [`Terrain::penetration`], but a point up to `margin` above the surface below it is
    /// returned too, with a negative depth (the gap) and that surface's normal: a contact that
    /// may close within the coming step.
    pub fn contact(&self, p: &Vector3<f64>, margin: f64) -> Option<Penetration> {
        if let Some(pen) = self.penetration(p) {
            return Some(pen);
        }
        let gap = p.z - self.height(p.x, p.y);
        (gap < margin).then(|| Penetration { depth: -gap, normal: Vector3::z() })
    }
}

impl Bump {
    fn contains_xy(&self, x: f64, y: f64) -> bool {
        x.abs() <= 0.5 * self.width && y >= self.start_y && y <= self.start_y + self.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_and_bump() {
        let t = Terrain { bump: Some(Bump { height: 0.05, start_y: 1.0, length: 0.5, width: 2.0 }) };
        assert_eq!(t.penetration(&Vector3::new(0.0, 0.0, 0.01)), None);
        let p = t.penetration(&Vector3::new(0.0, 0.0, -0.002)).unwrap();
        assert!((p.depth - 0.002).abs() < 1e-15 && p.normal == Vector3::z());
        let top = t.penetration(&Vector3::new(0.0, 1.2, 0.049)).unwrap();
        assert!((top.depth - 0.001).abs() < 1e-12 && top.normal == Vector3::z());
        let front = t.penetration(&Vector3::new(0.0, 1.001, 0.02)).unwrap();
        assert!((front.depth - 0.001).abs() < 1e-12 && front.normal == -Vector3::y());
        // a foot on the ground just in front of the bump, slid under its leading edge: pushed
        // back out through the side, not 50 mm up through the top
        let under = t.penetration(&Vector3::new(0.0, 1.0005, -0.0001)).unwrap();
        assert!((under.depth - 0.0005).abs() < 1e-12 && under.normal == -Vector3::y(), "{under:?}");
        assert_eq!(t.height(0.0, 1.2), 0.05);
        assert_eq!(t.height(0.0, 0.9), 0.0);
    }
}
