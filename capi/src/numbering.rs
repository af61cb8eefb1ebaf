//! The caller's numbering: C arrays count indices from the handle's index
//! base (0 or 1) and pass records as flat arrays. The core takes 0-based
//! `u32` records; this module converts, and puts the caller's own index back
//! into the errors that name one.

use crate::errors::{fail, mesh_error, pslg_error, Res};
use crate::status::LeppStatus;
use lepp_core::mesh::Mesh;
use lepp_core::{MeshError, Pslg, PslgError, Region};

/// The index base as an offset, or `LEPP_ERR_BAD_INDEX_BASE`.
pub(crate) fn check_base(base: i32) -> Res<i64> {
    if base == 0 || base == 1 {
        Ok(i64::from(base))
    } else {
        fail(LeppStatus::LEPP_ERR_BAD_INDEX_BASE, format!("index base {base}: must be 0 or 1"))
    }
}

/// `raw - base` as the core's index; a negative one becomes `u32::MAX`, which
/// no mesh reaches (sizes stop at 2^31 - 1), so the core refuses it as out of
/// range, in its own order of checks.
fn zero_based(raw: i32, base: i64) -> u32 {
    u32::try_from(i64::from(raw) - base).unwrap_or(u32::MAX)
}

/// A mesh from `xy` (x, y per vertex) and `triangles` (three indices each,
/// from `base`); errors in the caller's numbering.
#[cfg(test)]
fn mesh_from_flat(xy: &[f64], triangles: &[i32], base: i32) -> Res<Mesh> {
    mesh_and_flipped(xy, triangles, base).map(|(m, _)| m)
}

/// [`mesh_from_flat`], and the triangles the caller gave clockwise (stored
/// with corners 1 and 2 swapped), 0-based and increasing.
pub(crate) fn mesh_and_flipped(xy: &[f64], triangles: &[i32], base: i32) -> Res<(Mesh, Vec<u32>)> {
    let offset = check_base(base)?;
    let vertices = xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let tri: Vec<[u32; 3]> = triangles.chunks_exact(3).map(|c| [0, 1, 2].map(|k| zero_based(c[k], offset))).collect();
    let mesh = Mesh::from_triangles(vertices, &tri).map_err(|e| {
        let e = match e {
            MeshError::VertexIndexOutOfRange { triangle, corner, num_vertices, .. } => {
                let index = i64::from(triangles[3 * triangle + corner]);
                MeshError::VertexIndexOutOfRange { triangle, corner, index, num_vertices }
            }
            other => other,
        };
        mesh_error(e, base)
    })?;
    let flipped = (0..tri.len() as u32).filter(|&t| mesh.triangle(t)[1] != tri[t as usize][1]).collect();
    Ok((mesh, flipped))
}

/// Marks `list` (indices from `base`, which the handle has checked); a bad
/// index marks nothing and is named as the caller wrote it.
pub(crate) fn mark(mesh: &mut Mesh, list: &[i32], base: i32) -> Res<()> {
    mark_with(list, base, |zero| mesh.mark(zero))
}

/// `mark` of the 0-based `list` (refinement or coarsening marks), the bad
/// index named as the caller wrote it.
pub(crate) fn mark_with(list: &[i32], base: i32, mark: impl FnOnce(&[u32]) -> Result<(), MeshError>) -> Res<()> {
    let offset = check_base(base)?;
    let zero: Vec<u32> = list.iter().map(|&raw| zero_based(raw, offset)).collect();
    mark(&zero).map_err(|e| {
        let e = match e {
            MeshError::TriangleIndexOutOfRange { position, num_triangles, .. } => {
                MeshError::TriangleIndexOutOfRange { position, index: i64::from(list[position]), num_triangles }
            }
            other => other,
        };
        mesh_error(e, base)
    })
}

/// The PSLG of the C arrays: `xy` x, y per point; `segments` two point
/// indices each, from `base`; `markers` one per segment (NULL: all 0);
/// `holes` x, y each; `regions` x, y, id, max area (<= 0: no bound) each, as
/// in Triangle's region list.
pub(crate) fn pslg_from_flat(
    xy: &[f64],
    segments: &[i32],
    markers: Option<&[i32]>,
    holes: &[f64],
    regions: &[f64],
    base: i32,
) -> Res<Pslg> {
    let offset = check_base(base)?;
    let n = xy.len() / 2;
    let mut segs = Vec::with_capacity(segments.len() / 2);
    for (s, pair) in segments.chunks_exact(2).enumerate() {
        let mut out = [0u32; 2];
        for end in 0..2 {
            let index = i64::from(pair[end]);
            match u32::try_from(index - offset) {
                Ok(i) if (i as usize) < n => out[end] = i,
                _ => {
                    let e = PslgError::SegmentIndexOutOfRange { segment: s, end, index, num_points: n };
                    return Err(pslg_error(e, base));
                }
            }
        }
        segs.push(out);
    }
    Ok(Pslg {
        points: xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
        segments: segs,
        segment_markers: markers.map(<[i32]>::to_vec).unwrap_or_default(),
        holes: holes.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
        regions: regions
            .chunks_exact(4)
            .map(|r| Region { point: [r[0], r[1]], id: r[2] as i32, max_area: r[3] })
            .collect(),
        convex_hull: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message<T: std::fmt::Debug>(r: Res<T>) -> (LeppStatus, String) {
        let f = r.unwrap_err();
        (f.status, f.message)
    }

    #[test]
    fn one_based_triangles_and_errors_as_the_caller_wrote_them() {
        let xy = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let m = mesh_from_flat(&xy, &[1, 2, 3, 1, 3, 4], 1).unwrap();
        assert_eq!(m.triangle(1), [0, 2, 3]);
        let (s, e) = message(mesh_from_flat(&xy, &[1, 2, 3, 1, 3, 0], 1));
        assert_eq!(s, LeppStatus::LEPP_ERR_INDEX_OUT_OF_RANGE);
        assert_eq!(e, "triangle 2, corner 3: vertex index 0 out of range (mesh has 4 vertices)");
        let (_, e) = message(mesh_from_flat(&xy, &[0, 1, i32::MIN], 0));
        assert!(e.contains(&format!("vertex index {}", i32::MIN)), "{e}");
        // The core's order of checks holds: triangle 0's repeated vertex first.
        let (s, _) = message(mesh_from_flat(&xy, &[1, 1, 2, 0, 1, -1], 0));
        assert_eq!(s, LeppStatus::LEPP_ERR_REPEATED_VERTEX);
        let (s, e) = message(mesh_from_flat(&xy, &[1, 2, 3], 2));
        assert_eq!((s, e.as_str()), (LeppStatus::LEPP_ERR_BAD_INDEX_BASE, "index base 2: must be 0 or 1"));
    }

    #[test]
    fn marks_from_one_and_negative_marks() {
        let xy = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let mut m = mesh_from_flat(&xy, &[0, 1, 2, 0, 2, 3], 0).unwrap();
        mark(&mut m, &[2], 1).unwrap();
        assert_eq!(m.num_marked(), 1);
        m.clear_marks();
        let (s, e) = message(mark(&mut m, &[0, -1], 0));
        assert_eq!(s, LeppStatus::LEPP_ERR_INDEX_OUT_OF_RANGE);
        assert_eq!(e, "entry 1: triangle index -1 out of range (mesh has 2 triangles)");
        assert_eq!(m.num_marked(), 0, "a failed mark call marks nothing");
    }

    #[test]
    fn pslg_from_one() {
        let xy = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        let p = pslg_from_flat(&xy, &[1, 2, 2, 3, 3, 1], None, &[], &[0.2, 0.2, 5.0, 0.1], 1).unwrap();
        assert_eq!(p.segments, vec![[0, 1], [1, 2], [2, 0]]);
        assert_eq!((p.regions[0].id, p.regions[0].max_area), (5, 0.1));
        let (s, e) = message(pslg_from_flat(&xy, &[1, 2, 2, 4], None, &[], &[], 1));
        assert_eq!(s, LeppStatus::LEPP_ERR_INDEX_OUT_OF_RANGE);
        assert!(e.contains("segment 2") && e.contains('4'), "{e}");
    }
}
