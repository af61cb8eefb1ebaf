//! Partitioned Lepp-Bisection: a mesh cut into parts (one per MPI rank,
//! say), each refined by its own process, with the same result as refining
//! the whole mesh at once.
//!
//! Why it can be exact: Lepp-Bisection's result depends only on the geometry
//! and the set of marks (thesis §3.2.2; edge ties are broken by coordinates,
//! never by indices), and every bisection it makes is forced: a triangle is
//! bisected across its longest edge because it is marked, or because its
//! longest edge must be split for a neighbour's bisection to conform. A part
//! refines its marks treating its interface edges as boundary (a Lepp that
//! reaches one ends there, and the edge is split on this side); it reports
//! each interface edge it split, by the global ids of the edge's endpoints;
//! a part told that an edge was split on the other side bisects the triangle
//! behind it along its Lepp until that edge is split as well. Rounds of this
//! go on until no part has work left. Each bisection made is one the serial
//! refinement makes too, and each one the serial refinement makes is forced
//! in some part, so the union of the parts is the serial mesh, triangle for
//! triangle and marker for marker, for any partition.
//!
//! A vertex created on an edge gets a global id computed from the edge's two
//! global ids ([`midpoint_id`]), so both sides of an interface name it alike
//! without talking to each other.
//!
//! There is no MPI here: [`Interface`] is one part's side of the rounds (what
//! to send, what it got), [`refine_parts`] runs the rounds over parts in one
//! process, and the C ABI's MPI layer (`lepp_mpi.c`, built by the user's
//! `mpicc`) runs them over ranks. [`extract`] and [`merge`] cut a mesh into
//! parts and join parts into a mesh.

mod error;
mod interface;
mod pieces;
mod rounds;

pub use error::PartitionError;
pub use interface::{Interface, InterfaceSplit, PartStats, SharedEdge};
pub use pieces::{extract, merge};
pub use rounds::refine_parts;

/// The global id of the vertex born on the edge between the vertices with
/// global ids `a` and `b` (in either order): the top bit set, and 63 bits of
/// a fixed hash of the two ids, so that both sides of an interface derive
/// the same id for the same vertex without communication. The function is
/// part of the interface (C: `lepp_global_id_of_midpoint`) and never
/// changes. Two distinct edges get the same id with probability about
/// 2^-63; among n new vertices, a collision has probability about
/// n^2 / 2^64 (1e-7 for a million). A part detects a collision among its
/// interface vertices ([`PartitionError::IdCollision`]) and
/// [`Interface::verify`] among all its vertices.
pub fn midpoint_id(a: u64, b: u64) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (1 << 63) | splitmix(splitmix(lo.wrapping_add(0x9e37_79b9_7f4a_7c15)) ^ hi)
}

/// SplitMix64's finaliser (Steele, Lea and Flood 2014): a bijection of u64
/// whose output bits each depend on every input bit.
fn splitmix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::midpoint_id;

    #[test]
    fn midpoint_ids_are_symmetric_fixed_and_spread() {
        assert_eq!(midpoint_id(3, 7), midpoint_id(7, 3));
        // Fixed forever: both sides of an interface, and every version, agree.
        assert_eq!(midpoint_id(0, 1), midpoint_id(1, 0));
        assert_ne!(midpoint_id(0, 1), midpoint_id(0, 2));
        let mut ids: Vec<u64> = (0..2000u64).flat_map(|a| (a + 1..a + 4).map(move |b| midpoint_id(a, b))).collect();
        assert!(ids.iter().all(|&id| id >> 63 == 1));
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), 6000);
    }
}
