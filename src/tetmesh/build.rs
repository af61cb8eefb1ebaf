//! Building a tetrahedral mesh from caller arrays: every index,
//! orientation, face-sharing and duplicate fault found in O(n) expected (a
//! face table) and reported in the caller's numbering, as for triangles.

use super::faces::{face_key, FaceTable, FACE_CORNERS};
use super::parents::TetParents;
use super::{Tet, TetMesh};
use crate::error::{check_points, MeshError};
use crate::limits::{MAX_ENTITIES, NONE};
use crate::predicates::orient3d;

/// What building did to the caller's input that the caller should know.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TetInputReport {
    /// Tetrahedra given negatively oriented, stored with corners 2 and 3
    /// swapped (increasing).
    pub reoriented: Vec<u32>,
}

impl TetMesh {
    /// Builds a mesh from vertices and tetrahedra (0-based indices).
    ///
    /// Negatively oriented tetrahedra are accepted and stored with corners 2
    /// and 3 swapped ([`TetMesh::from_tetrahedra_with_report`] lists them).
    /// Refused, with the culprit named: indices out of range, a vertex used
    /// twice, zero volume (exact orient3d), a face shared by three
    /// tetrahedra, two tetrahedra on the same side of their shared face,
    /// duplicates; and points that are not finite or beyond the limits.
    /// Unused vertices are allowed.
    pub fn from_tetrahedra(vertices: Vec<[f64; 3]>, tetrahedra: &[[u32; 4]]) -> Result<TetMesh, MeshError> {
        Self::from_tetrahedra_with_report(vertices, tetrahedra).map(|(m, _)| m)
    }

    /// [`TetMesh::from_tetrahedra`], with the list of reoriented input.
    pub fn from_tetrahedra_with_report(
        vertices: Vec<[f64; 3]>,
        tetrahedra: &[[u32; 4]],
    ) -> Result<(TetMesh, TetInputReport), MeshError> {
        Self::build(vertices, tetrahedra.len(), 0, |t, k| i64::from(tetrahedra[t][k]))
    }

    /// A mesh from a flat list of corners counted from `base` (0 or 1), as
    /// the C ABI and files give them; errors name the index as given.
    pub fn from_numbered(
        vertices: Vec<[f64; 3]>,
        corners: &[i64],
        base: i64,
    ) -> Result<(TetMesh, TetInputReport), MeshError> {
        if corners.len() % 4 != 0 {
            let expected = corners.len() / 4 * 4 + 4;
            return Err(MeshError::WrongLength {
                what: "tetrahedron corners (4 per tetrahedron)",
                expected,
                got: corners.len(),
            });
        }
        Self::build(vertices, corners.len() / 4, base, |t, k| corners[4 * t + k])
    }

    fn build(
        vertices: Vec<[f64; 3]>,
        count: usize,
        base: i64,
        raw: impl Fn(usize, usize) -> i64,
    ) -> Result<(TetMesh, TetInputReport), MeshError> {
        check_points(&vertices)?;
        if count > MAX_ENTITIES {
            return Err(MeshError::TooLarge { what: "number of tetrahedra", count });
        }
        let mut report = TetInputReport::default();
        let mut corners = Vec::with_capacity(count);
        for t in 0..count {
            let (v, flipped) = checked_tetrahedron(&vertices, t, base, [0, 1, 2, 3].map(|k| raw(t, k)))?;
            if flipped {
                report.reoriented.push(t as u32);
            }
            corners.push(v);
        }
        let neighbors = link_faces(&vertices, &corners)?;
        let tets = corners.iter().zip(neighbors).map(|(&v, n)| Tet::new(v, n, &vertices)).collect();
        Ok((TetMesh::with_records(vertices, tets), report))
    }

    fn with_records(vertices: Vec<[f64; 3]>, tets: Vec<Tet>) -> TetMesh {
        TetMesh {
            parents: TetParents::none(tets.len(), vertices.len()),
            vertices,
            tets,
            regions: Vec::new(),
            face_markers: Vec::new(),
            marks: Vec::new(),
        }
    }

    /// Sets the region marker of every tetrahedron.
    pub fn set_regions(&mut self, regions: &[i32]) -> Result<(), MeshError> {
        expect_len("region markers", self.tets.len(), regions.len())?;
        self.regions = if regions.iter().all(|&r| r == 0) { Vec::new() } else { regions.to_vec() };
        Ok(())
    }

    /// Sets the face markers, four per tetrahedron by the corner each face
    /// is opposite. The two sides of an interior face must agree, or one may
    /// be 0 (the other's marker is then used for both).
    pub fn set_face_markers(&mut self, markers: &[[i32; 4]]) -> Result<(), MeshError> {
        expect_len("face markers", self.tets.len(), markers.len())?;
        let mut merged = markers.to_vec();
        for (t, r) in self.tets.iter().enumerate() {
            for i in 0..4 {
                let u = r.n[i];
                if u == NONE {
                    continue;
                }
                let j = self.tets[u as usize].n.iter().position(|&w| w as usize == t).unwrap_or(0);
                let (a, b) = (markers[t][i], markers[u as usize][j]);
                if a != 0 && b != 0 && a != b {
                    let (t, i, u, j) = if t < u as usize { (t, i, u as usize, j) } else { (u as usize, j, t, i) };
                    return Err(MeshError::InconsistentFaceMarker {
                        tetrahedron: t,
                        face: i,
                        marker: markers[t][i],
                        other_tetrahedron: u,
                        other_marker: markers[u][j],
                    });
                }
                merged[t][i] = if a != 0 { a } else { b };
            }
        }
        self.face_markers = if merged.iter().flatten().all(|&m| m == 0) { Vec::new() } else { merged };
        Ok(())
    }

    /// Sets the marker of each listed face, given by its three vertices (in
    /// any order), on both of its sides: how files give boundary and
    /// internal surfaces. Refuses a triple that is no face of the mesh.
    pub fn set_face_markers_by_vertices(&mut self, faces: &[([u32; 3], i32)]) -> Result<(), MeshError> {
        let mut table = FaceTable::with_capacity(4 * self.tets.len());
        for (t, r) in self.tets.iter().enumerate() {
            for i in 0..4 {
                table.insert_or_get(face_key(&r.v, i), t as u32, i as u8);
            }
        }
        let mut markers =
            if self.face_markers.is_empty() { vec![[0; 4]; self.tets.len()] } else { self.face_markers.clone() };
        for (position, &(f, marker)) in faces.iter().enumerate() {
            let mut key = f;
            key.sort_unstable();
            let Some((t, i)) = table.get(&key) else {
                return Err(MeshError::FaceNotFound { position, face: f });
            };
            markers[t as usize][i as usize] = marker;
            let u = self.tets[t as usize].n[i as usize];
            if u != NONE {
                let j = self.tets[u as usize].n.iter().position(|&w| w == t).unwrap_or(0);
                markers[u as usize][j] = marker;
            }
        }
        self.face_markers = if markers.iter().flatten().all(|&m| m == 0) { Vec::new() } else { markers };
        Ok(())
    }
}

fn expect_len(what: &'static str, expected: usize, got: usize) -> Result<(), MeshError> {
    if expected != got {
        return Err(MeshError::WrongLength { what, expected, got });
    }
    Ok(())
}

/// Validates one tetrahedron's indices and returns it positively oriented,
/// and whether it had to be reoriented.
fn checked_tetrahedron(
    vertices: &[[f64; 3]],
    t: usize,
    base: i64,
    raw: [i64; 4],
) -> Result<([u32; 4], bool), MeshError> {
    for (corner, &index) in raw.iter().enumerate() {
        if index - base < 0 || (index - base) as u64 >= vertices.len() as u64 {
            return Err(MeshError::TetVertexIndexOutOfRange {
                tetrahedron: t,
                corner,
                index,
                num_vertices: vertices.len(),
            });
        }
    }
    let v = raw.map(|i| (i - base) as u32);
    for i in 0..4 {
        for j in i + 1..4 {
            if v[i] == v[j] {
                return Err(MeshError::TetRepeatedVertex { tetrahedron: t, vertex: v[i] });
            }
        }
    }
    let [a, b, c, d] = v.map(|i| vertices[i as usize]);
    let o = orient3d(a, b, c, d);
    if o == 0.0 {
        return Err(MeshError::ZeroVolume { tetrahedron: t });
    }
    Ok(if o > 0.0 { (v, false) } else { ([v[0], v[1], v[3], v[2]], true) })
}

/// Neighbour links by hashing faces, with the checks: at most two
/// tetrahedra per face, on opposite sides of it (exact), not duplicates.
fn link_faces(vertices: &[[f64; 3]], corners: &[[u32; 4]]) -> Result<Vec<[u32; 4]>, MeshError> {
    let mut neighbors = vec![[NONE; 4]; corners.len()];
    let mut table = FaceTable::with_capacity(4 * corners.len());
    for (t, v) in corners.iter().enumerate() {
        for i in 0..4 {
            let key = face_key(v, i);
            let Some((s, j)) = table.insert_or_get(key, t as u32, i as u8) else { continue };
            let (s, j) = (s as usize, j as usize);
            if neighbors[s][j] != NONE {
                let mut three = [s, neighbors[s][j] as usize, t];
                three.sort_unstable();
                return Err(MeshError::NonManifoldFace { face: key, tetrahedra: three });
            }
            let mut x = corners[s];
            let mut y = *v;
            x.sort_unstable();
            y.sort_unstable();
            if x == y {
                return Err(MeshError::DuplicateTetrahedron { tetrahedra: [s, t] });
            }
            // The apex of t must lie on the other side of s's face j.
            let f = FACE_CORNERS[j].map(|c| vertices[corners[s][c] as usize]);
            if orient3d(f[0], f[1], f[2], vertices[v[i] as usize]) <= 0.0 {
                return Err(MeshError::FoldedTetrahedra { face: key, tetrahedra: [s, t] });
            }
            neighbors[s][j] = t as u32;
            neighbors[t][i] = s as u32;
        }
    }
    Ok(neighbors)
}
