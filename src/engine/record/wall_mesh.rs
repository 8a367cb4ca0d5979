//! Walls as triangles for the snapshots, at their current placement: a mesh wall's triangles
//! as they stand (moved and deformed), a bounded plane's rectangle as two triangles, and an
//! unbounded plane as a square of the domain's diagonal centred where the domain's centre
//! projects onto it (a half-space has no edge to draw; the square covers the domain).

use crate::engine::walls::{Wall, WallShape};
use nalgebra::Vector3;

/// All walls merged into one triangle set: vertices, triangles and, per triangle, the index of
/// its wall in `walls`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WallTriangles {
    /// Vertex positions (m).
    pub vertices: Vec<Vector3<f64>>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[usize; 3]>,
    /// Wall index of each triangle.
    pub wall: Vec<f64>,
}

/// The triangles of `walls`, with `domain` (min, max corners, m) sizing unbounded planes.
pub fn wall_triangles(walls: &[Wall], domain: (Vector3<f64>, Vector3<f64>)) -> WallTriangles {
    let mut out = WallTriangles::default();
    for (w, wall) in walls.iter().enumerate() {
        let base = out.vertices.len();
        let before = out.triangles.len();
        match &wall.shape {
            WallShape::Mesh(m) => {
                let mesh = m.mesh();
                out.vertices.extend_from_slice(mesh.vertices());
                out.triangles.extend(mesh.triangles().iter().map(|t| {
                    [
                        base + t[0] as usize,
                        base + t[1] as usize,
                        base + t[2] as usize,
                    ]
                }));
            }
            WallShape::Plane {
                point,
                normal,
                bounds,
            } => {
                let (centre, u, hu, hv) = match bounds {
                    Some(b) => (*point, b.u_axis, b.half_u_m, b.half_v_m),
                    None => {
                        let mid = 0.5 * (domain.0 + domain.1);
                        let half = 0.5 * (domain.1 - domain.0).norm();
                        let centre = mid - normal * normal.dot(&(mid - point));
                        (centre, any_perpendicular(normal), half, half)
                    }
                };
                let v = normal.cross(&u);
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    out.vertices.push(centre + u * (a * hu) + v * (b * hv));
                }
                out.triangles
                    .extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
            }
        }
        out.wall
            .resize(out.wall.len() + out.triangles.len() - before, w as f64);
    }
    out
}

/// A unit vector perpendicular to the unit vector `n`.
fn any_perpendicular(n: &Vector3<f64>) -> Vector3<f64> {
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    (helper - n * n.dot(&helper)).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planes_become_squares_and_rectangles() {
        let floor = Wall::new(
            WallShape::plane(Vector3::new(0.0, 0.0, -1.0), Vector3::z()).unwrap(),
            0,
        );
        let sheet = Wall::new(
            WallShape::rectangle(Vector3::zeros(), Vector3::x(), Vector3::y(), 2.0, 0.5).unwrap(),
            0,
        );
        let t = wall_triangles(
            &[floor, sheet],
            (Vector3::new(-1.0, -1.0, 0.0), Vector3::new(1.0, 1.0, 2.0)),
        );
        assert_eq!(t.triangles.len(), 4);
        assert_eq!(t.wall, [0.0, 0.0, 1.0, 1.0]);
        // The floor's square lies in z = -1, centred under the domain centre (0, 0, 1).
        assert!(t.vertices[..4].iter().all(|p| p.z == -1.0));
        let centre: Vector3<f64> = t.vertices[..4].iter().sum::<Vector3<f64>>() / 4.0;
        assert!(centre.norm() - 1.0 < 1e-15 && centre.x.abs() < 1e-15);
        // The sheet spans ±2 along y and ±0.5 along x × y = z, in the plane x = 0.
        assert!(t.vertices[4..].iter().all(|p| p.x == 0.0));
        let ymax = t.vertices[4..].iter().map(|p| p.y).fold(f64::MIN, f64::max);
        let zmax = t.vertices[4..].iter().map(|p| p.z).fold(f64::MIN, f64::max);
        assert_eq!((ymax, zmax), (2.0, 0.5));
    }
}
