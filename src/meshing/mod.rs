//! Quality meshing of planar straight-line graphs, in the order a mesh is
//! made: the graph and its validation ([`pslg`]), its constrained Delaunay
//! triangulation in lepp's canonical form ([`cdt`]), constrained Delaunay
//! insertion of one point with Lawson's flips ([`insertion`]), and
//! Lepp-Delaunay quality refinement over it ([`lepp_delaunay`]).

pub mod cdt;
pub mod insertion;
pub mod lepp_delaunay;
pub mod pslg;
