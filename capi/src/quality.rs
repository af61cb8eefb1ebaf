//! Quality measures of a whole mesh.

use crate::boundary::ffi_boundary;
use crate::errors::fail;
use crate::handle::{handle, LeppMesh};
use crate::status::LeppStatus;
use crate::types::{LeppQuality, LeppSummary};
use crate::versioned::{check_versioned, write_versioned};
use lepp_core::quality::Summary;

/// Measures the mesh into `*out`; set `out->size = sizeof(LeppQuality)` first.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_quality(mesh: *const LeppMesh, out: *mut LeppQuality) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_quality", mesh, {
        let h = handle(mesh)?;
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let size = check_versioned(out, "out", "LeppQuality")?;
        let s = h.mesh.statistics();
        let q = &s.quality;
        let n = q.num_triangles;
        write_versioned(
            out,
            LeppQuality {
                size: std::mem::size_of::<LeppQuality>(),
                num_triangles: n,
                num_vertices: h.mesh.num_vertices(),
                min_angle: summary(&q.min_angle),
                max_angle: summary(&q.max_angle),
                aspect_ratio: summary(&q.aspect_ratio),
                radius_ratio: summary(&q.radius_ratio),
                edge_ratio: summary(&q.edge_ratio),
                shape: summary(&q.shape),
                scaled_jacobian: summary(&q.scaled_jacobian),
                area: summary(&q.area),
                total_area: q.total_area,
                terminal_ratio: if n == 0 { 0.0 } else { s.terminal_ratio },
                quasi_equilateral_ratio: if n == 0 { 0.0 } else { s.quasi_equilateral_ratio },
                num_quasi_equilateral: q.quasi_equilateral,
                regions: q.regions,
            },
            size,
        );
        Ok(())
    })
}

fn summary(s: &Summary) -> LeppSummary {
    LeppSummary { min: s.min, max: s.max, mean: s.mean }
}
