//! The rounds of a partitioned refinement over parts in one process: what
//! the MPI layer does over ranks, with the messages passed in memory, the
//! parts of a round refined on up to `threads` threads.

use super::{Interface, PartStats, PartitionError};
use crate::mesh::Mesh;

/// Refines the marks of every part, `parts[r]` being rank `r`, in rounds
/// until no part has work left. The union of the parts is then the mesh a
/// serial refinement of all their marks gives. The statistics are summed
/// over the parts, except `rounds`, the number of rounds.
pub fn refine_parts(parts: &mut [(&mut Mesh, &mut Interface)]) -> Result<PartStats, PartitionError> {
    refine_parts_threaded(parts, 1)
}

/// [`refine_parts`] with the parts of each round refined on up to `threads`
/// threads (scoped, for the call; 0 counts as 1). Every part's arrays are
/// the same for any thread count: a round refines each part from its own
/// state and the messages of the round before, and messages are delivered
/// in rank order.
pub fn refine_parts_threaded(
    parts: &mut [(&mut Mesh, &mut Interface)],
    threads: usize,
) -> Result<PartStats, PartitionError> {
    for (r, (mesh, interface)) in parts.iter_mut().enumerate() {
        if interface.rank() != r as u32 {
            return Err(PartitionError::RankMismatch { expected: r as u32, found: interface.rank() });
        }
        interface.begin(mesh)?;
    }
    let mut rounds = 0;
    while parts.iter().any(|(_, i)| i.has_work()) {
        rounds += 1;
        each_part(parts, threads, |_, mesh, interface| interface.refine_round(mesh).map(|_| ()))?;
        let mail = post(parts)?;
        each_part(parts, threads, |r, mesh, interface| {
            for (from, edges) in &mail[r] {
                interface.accept(mesh, *from, edges)?;
            }
            Ok(())
        })?;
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

/// A part's messages of a round: (sender, its splits) by ascending sender.
type Inbox = Vec<(u32, Vec<[u64; 2]>)>;

/// The round's outgoing splits as each part's inbox: (from, edges) in
/// ascending `from`, each list in the order made.
fn post(parts: &[(&mut Mesh, &mut Interface)]) -> Result<Vec<Inbox>, PartitionError> {
    let mut mail: Vec<Inbox> = vec![Vec::new(); parts.len()];
    for (from, (_, interface)) in parts.iter().enumerate() {
        for split in interface.outgoing() {
            let Some(inbox) = mail.get_mut(split.rank as usize) else {
                return Err(PartitionError::NoSuchRank { from: from as u32, rank: split.rank, parts: parts.len() });
            };
            match inbox.last_mut() {
                Some((f, edges)) if *f == from as u32 => edges.push(split.edge),
                _ => inbox.push((from as u32, vec![split.edge])),
            }
        }
    }
    Ok(mail)
}

/// Runs `work(rank, mesh, interface)` on every part, on this thread and up
/// to `threads - 1` more (part r on thread r % threads); the error of the
/// lowest rank wins, so the outcome does not depend on the thread count. If
/// the system refuses a thread, this one does its share.
fn each_part<F>(parts: &mut [(&mut Mesh, &mut Interface)], threads: usize, work: F) -> Result<(), PartitionError>
where
    F: Fn(usize, &mut Mesh, &mut Interface) -> Result<(), PartitionError> + Sync,
{
    let n = parts.len();
    let threads = threads.clamp(1, n.max(1));
    if threads == 1 {
        return parts.iter_mut().enumerate().try_for_each(|(r, (m, i))| work(r, m, i));
    }
    // Part r goes to thread r % threads (handed over at the thread's start,
    // the outcomes back at its join: threads::on_threads).
    let mut lists: Vec<Vec<(usize, &mut (&mut Mesh, &mut Interface))>> = (0..threads).map(|_| Vec::new()).collect();
    for (r, part) in parts.iter_mut().enumerate() {
        lists[r % threads].push((r, part));
    }
    let run = |list: Vec<(usize, &mut (&mut Mesh, &mut Interface))>| {
        list.into_iter().map(|(r, part)| (r, work(r, &mut *part.0, &mut *part.1))).collect::<Vec<_>>()
    };
    let mut outcomes: Vec<(usize, Result<(), PartitionError>)> =
        crate::threads::on_threads(lists, "lepp-part", run, run).into_iter().flatten().collect();
    // The lowest rank's error wins, whatever the thread count.
    outcomes.sort_unstable_by_key(|o| o.0);
    for (_, outcome) in outcomes {
        outcome?;
    }
    Ok(())
}
