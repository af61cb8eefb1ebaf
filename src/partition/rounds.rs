//! The rounds of a partitioned refinement over parts in one process: what
//! the MPI layer does over ranks, with the messages passed in memory.

use super::{Interface, PartStats, PartitionError};
use crate::mesh::Mesh;

/// Refines the marks of every part, `parts[r]` being rank `r`, in rounds
/// until no part has work left. The union of the parts is then the mesh a
/// serial refinement of all their marks gives. The statistics are summed
/// over the parts, except `rounds`, the number of rounds.
pub fn refine_parts(parts: &mut [(&mut Mesh, &mut Interface)]) -> Result<PartStats, PartitionError> {
    for (r, (mesh, interface)) in parts.iter_mut().enumerate() {
        if interface.rank() != r as u32 {
            return Err(PartitionError::RankMismatch { expected: r as u32, found: interface.rank() });
        }
        interface.begin(mesh)?;
    }
    let mut rounds = 0;
    while parts.iter().any(|(_, i)| i.has_work()) {
        rounds += 1;
        // mail[to] lists (from, edges) in ascending `from`.
        let mut mail: Vec<Vec<(u32, Vec<[u64; 2]>)>> = vec![Vec::new(); parts.len()];
        for (from, (mesh, interface)) in parts.iter_mut().enumerate() {
            interface.refine_round(mesh)?;
            for split in interface.outgoing() {
                let to = split.rank as usize;
                let Some(inbox) = mail.get_mut(to) else {
                    return Err(PartitionError::NoSuchRank { from: from as u32, rank: split.rank, parts: parts.len() });
                };
                match inbox.last_mut() {
                    Some((f, edges)) if *f == from as u32 => edges.push(split.edge),
                    _ => inbox.push((from as u32, vec![split.edge])),
                }
            }
        }
        for ((mesh, interface), inbox) in parts.iter_mut().zip(mail) {
            for (from, edges) in inbox {
                interface.accept(mesh, from, &edges)?;
            }
        }
    }
    let mut total = PartStats { rounds, ..PartStats::default() };
    for (mesh, interface) in parts.iter_mut() {
        let s = interface.end(mesh)?;
        total.splits_sent += s.splits_sent;
        total.splits_received += s.splits_received;
        total.bisections += s.bisections;
        total.new_vertices += s.new_vertices;
    }
    Ok(total)
}
