//! Sphere–triangle contact: the closest point of a triangle to a sphere centre (face, edge or
//! vertex region; Ericson, *Real-Time Collision Detection*, 2005, §5.1.5) and the shared
//! [`ContactGeometry`] of a sphere against a wall point. Derivation: `docs/geometry.md`.

use crate::engine::contact::ContactGeometry;
use nalgebra::Vector3;

/// Which part of a triangle is closest to a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TriangleFeature {
    /// The interior of the face (the point projects inside the triangle).
    Face,
    /// Edge `k` of the triangle, between local vertices k and (k+1) mod 3.
    Edge(u8),
    /// Local vertex `k` of the triangle.
    Vertex(u8),
}

/// Closest point of a triangle to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoint {
    /// The closest point (m).
    pub point: Vector3<f64>,
    /// Barycentric weights of `point` on vertices (a, b, c); they sum to 1.
    pub barycentric: [f64; 3],
    /// The region of the triangle the point lies in.
    pub feature: TriangleFeature,
}

/// Closest point on triangle (a, b, c) to `p`, by Voronoi regions of the vertices, edges and
/// face (Ericson 2005, §5.1.5). Exact branches: a point that projects onto an edge is reported
/// as that edge, not as the face, so shared edges are seen identically from both triangles.
pub fn closest_point_on_triangle(
    p: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
) -> ClosestPoint {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return vertex(*a, 0);
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return vertex(*b, 1);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return ClosestPoint {
            point: a + ab * v,
            barycentric: [1.0 - v, v, 0.0],
            feature: TriangleFeature::Edge(0),
        };
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return vertex(*c, 2);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return ClosestPoint {
            point: a + ac * w,
            barycentric: [1.0 - w, 0.0, w],
            feature: TriangleFeature::Edge(2),
        };
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return ClosestPoint {
            point: b + (c - b) * w,
            barycentric: [0.0, 1.0 - w, w],
            feature: TriangleFeature::Edge(1),
        };
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    ClosestPoint {
        point: a + ab * v + ac * w,
        barycentric: [1.0 - v - w, v, w],
        feature: TriangleFeature::Face,
    }
}

fn vertex(point: Vector3<f64>, k: u8) -> ClosestPoint {
    let mut barycentric = [0.0; 3];
    barycentric[k as usize] = 1.0;
    ClosestPoint {
        point,
        barycentric,
        feature: TriangleFeature::Vertex(k),
    }
}

/// Kinematics of a sphere (centre, radius, velocity, angular velocity) meeting a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereState {
    /// Centre (m).
    pub centre: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
    /// Translational velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub omega: Vector3<f64>,
}

/// Contact geometry of a sphere against a wall whose surface point nearest the centre lies at
/// signed distance `distance` along the unit `normal` (pointing from the wall to the centre).
///
/// overlap δ = r − distance; contact point at the middle of the overlap, x_c = c − (r − δ/2) n,
/// so branch_i = −(r − δ/2) n (the same convention as sphere–sphere contacts, which put the
/// point midway between the surfaces); relative velocity v_i + ω_i × branch_i − v_wall(x_c).
/// `wall_velocity` is the wall's velocity at the contact point (a wall's rotation enters only
/// through it).
pub fn sphere_wall_geometry(
    sphere: &SphereState,
    normal: &Vector3<f64>,
    distance: f64,
    wall_velocity: &Vector3<f64>,
) -> ContactGeometry {
    let overlap = sphere.radius - distance;
    let branch_i = -(sphere.radius - 0.5 * overlap) * normal;
    ContactGeometry {
        normal: *normal,
        overlap,
        relative_velocity: sphere.velocity + sphere.omega.cross(&branch_i) - wall_velocity,
        branch_i,
        branch_j: Vector3::zeros(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> [Vector3<f64>; 3] {
        [Vector3::zeros(), Vector3::x(), Vector3::y()]
    }

    #[test]
    fn regions() {
        let [a, b, c] = tri();
        let cases = [
            (
                Vector3::new(0.2, 0.2, 1.0),
                TriangleFeature::Face,
                Vector3::new(0.2, 0.2, 0.0),
            ),
            (
                Vector3::new(0.5, -1.0, 1.0),
                TriangleFeature::Edge(0),
                Vector3::new(0.5, 0.0, 0.0),
            ),
            (
                Vector3::new(1.0, 1.0, 0.3),
                TriangleFeature::Edge(1),
                Vector3::new(0.5, 0.5, 0.0),
            ),
            (
                Vector3::new(-1.0, 0.5, 0.0),
                TriangleFeature::Edge(2),
                Vector3::new(0.0, 0.5, 0.0),
            ),
            (Vector3::new(-1.0, -1.0, 2.0), TriangleFeature::Vertex(0), a),
            (Vector3::new(3.0, -0.5, 0.0), TriangleFeature::Vertex(1), b),
            (Vector3::new(-0.1, 4.0, 1.0), TriangleFeature::Vertex(2), c),
        ];
        for (p, feature, q) in cases {
            let cp = closest_point_on_triangle(&p, &a, &b, &c);
            assert_eq!(cp.feature, feature, "{p:?}");
            // Inputs are exact binary fractions: the closest point is exact to round-off.
            assert!((cp.point - q).norm() < 1e-15, "{p:?}: {:?}", cp.point);
            let from_bary = a * cp.barycentric[0] + b * cp.barycentric[1] + c * cp.barycentric[2];
            assert!((from_bary - cp.point).norm() < 1e-15);
        }
    }

    #[test]
    fn wall_geometry_relative_velocity() {
        let s = SphereState {
            centre: Vector3::new(0.0, 0.0, 0.9e-3),
            radius: 1e-3,
            velocity: Vector3::new(1.0, 0.0, -2.0),
            omega: Vector3::new(0.0, 1000.0, 0.0),
        };
        let g = sphere_wall_geometry(&s, &Vector3::z(), 0.9e-3, &Vector3::new(0.5, 0.0, 0.0));
        assert!((g.overlap - 0.1e-3).abs() < 1e-18);
        // branch = −0.95 mm z; ω × branch = (1000 ŷ) × (−0.95e-3 ẑ) = −0.95 x̂.
        let expected = Vector3::new(1.0 - 0.95 - 0.5, 0.0, -2.0);
        assert!((g.relative_velocity - expected).norm() < 1e-14);
    }
}
