//! # lepp — Rivara's longest-edge algorithms for 2-D triangle meshes
//!
//! * **Lepp-Bisection** ([`bisection`]): refine a marked set of triangles of any
//!   conforming mesh along longest-edge propagating paths. The mesh stays
//!   conforming, angles never drop below half the input's smallest, and the
//!   result does not depend on the order of the marks (the output arrays are
//!   bit-identical for any order).
//! * **Lepp-Delaunay** ([`meshing::lepp_delaunay`]): quality meshes of planar
//!   straight-line graphs ([`meshing::pslg`]): the constrained Delaunay
//!   triangulation ([`meshing::cdt`]) refined by constrained Delaunay
//!   insertion ([`meshing::insertion`]) of Lepp terminal-edge midpoints or
//!   centroids until no angle is below θ.
//! * Quality measures with the definitions of VTK's `vtkMeshQuality` ([`quality`]).
//!
//! The core is safe Rust over a compact triangle/neighbour array structure
//! ([`mesh::Mesh`]). The C ABI (`liblepp.so`, `liblepp.a`, `include/lepp.h`)
//! is the separate crate in `capi/` of the repository, the only place with
//! `unsafe`.

#![forbid(unsafe_code)]

pub mod bisection;
pub mod budget;
pub mod coarsening;
pub mod error;
pub mod formats;
/// Meshes and PSLGs made in code and a seeded RNG, for tests and reports:
/// behind the `fixtures` feature, not part of the default API.
#[cfg(any(test, feature = "fixtures"))]
pub mod generate;
pub mod geometry;
pub mod limits;
pub mod marking;
pub mod mesh;
pub mod meshing;
pub mod partition;
pub mod predicates;
pub mod quality;
pub mod tet_bisection;
pub mod tet_marking;
pub mod tet_quality;
pub mod tetmesh;
mod threads;
pub mod transfer;

pub use bisection::RefineStats;
pub use budget::{Budget, Progress, Stop};
pub use coarsening::CoarsenStats;
pub use error::{MeshError, PslgError};
pub use mesh::{CoarsenMaps, Mesh, NONE};
pub use meshing::cdt::PslgReport;
pub use meshing::lepp_delaunay::{Criterion, QualityParams, QualityStats, Strategy};
pub use meshing::pslg::{Pslg, Region};
pub use tet_bisection::TetRefineStats;
pub use tetmesh::{TetInputReport, TetMesh};
