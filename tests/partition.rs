//! Partitioned Lepp-Bisection equals the serial one: for random and
//! adversarial meshes, partitions and marks, the union of the refined parts
//! is the serially refined mesh (the same triangles by exact coordinates,
//! the same edge and triangle markers), every part is a valid mesh, the
//! interfaces agree on both sides, and no vertex has two global ids.

mod hash;

use lepp::generate::{self, Rng};
use lepp::partition::{self, Interface, PartitionError, SharedEdge};
use lepp::Mesh;
use proptest::prelude::*;
use std::collections::HashMap;

type Part = (Mesh, Interface);

/// Each triangle as (corner coordinates as bits, edge markers, region),
/// rotated to start at its smallest corner; sorted.
fn canonical(m: &Mesh) -> Vec<([[u64; 2]; 3], [i32; 3], i32)> {
    let mut out: Vec<_> = (0..m.num_triangles() as u32)
        .map(|t| {
            let (p, mk) = (m.points(t), m.edge_markers(t));
            let k = (0..3).min_by(|&i, &j| p[i].partial_cmp(&p[j]).unwrap()).unwrap();
            let at = |j: usize| (j + k) % 3;
            let bits = |q: [f64; 2]| [q[0].to_bits(), q[1].to_bits()];
            ([bits(p[at(0)]), bits(p[at(1)]), bits(p[at(2)])], [mk[at(0)], mk[at(1)], mk[at(2)]], m.triangle_marker(t))
        })
        .collect();
    out.sort_unstable();
    out
}

/// Markers that tell edges and regions apart: boundary edges by direction,
/// some interior edges too, regions by centroid.
fn with_markers(mut m: Mesh, seed: u64) -> Mesh {
    let mut rng = Rng::new(seed);
    let mut edge = Vec::new();
    let mut seen = HashMap::new();
    for t in 0..m.num_triangles() as u32 {
        let v = m.triangle(t);
        let mut mk = [0; 3];
        for (i, marker) in mk.iter_mut().enumerate() {
            let key = (v[(i + 1) % 3].min(v[(i + 2) % 3]), v[(i + 1) % 3].max(v[(i + 2) % 3]));
            *marker = *seen.entry(key).or_insert_with(|| if rng.below(5) == 0 { 1 + rng.below(4) as i32 } else { 0 });
        }
        edge.push(mk);
    }
    m.set_edge_markers(&edge).unwrap();
    let regions: Vec<i32> = (0..m.num_triangles() as u32)
        .map(|t| {
            let p = m.points(t);
            i32::from(p[0][0] + p[1][0] + p[2][0] > 1.5 * (p[0][1] + p[1][1] + p[2][1]))
        })
        .collect();
    m.set_triangle_markers(&regions).unwrap();
    m
}

fn centroid(m: &Mesh, t: u32) -> [f64; 2] {
    let p = m.points(t);
    [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0]
}

#[derive(Clone, Copy, Debug)]
enum Cut {
    /// Each triangle in a random part: fragmented parts, many interfaces,
    /// parts touching at a vertex only.
    Random,
    /// Vertical strips: long Lepps cross several parts.
    Strips,
    /// Sectors around the centre.
    Sectors,
}

fn cut(m: &Mesh, parts: u32, how: Cut, seed: u64) -> Vec<u32> {
    let mut rng = Rng::new(seed);
    let (lo, hi) = (0..m.num_vertices()).fold(([f64::MAX; 2], [f64::MIN; 2]), |(lo, hi), v| {
        let p = m.vertices()[v];
        ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
    });
    (0..m.num_triangles() as u32)
        .map(|t| {
            let c = centroid(m, t);
            let (x, y) = ((c[0] - lo[0]) / (hi[0] - lo[0]), (c[1] - lo[1]) / (hi[1] - lo[1]));
            let k = match how {
                Cut::Random => rng.below(parts as usize) as u32,
                Cut::Strips => (x * parts as f64) as u32,
                Cut::Sectors => {
                    (((y - 0.5).atan2(x - 0.5) + std::f64::consts::PI) / std::f64::consts::TAU * parts as f64) as u32
                }
            };
            k.min(parts - 1)
        })
        .collect()
}

fn refine(parts: &mut [Part]) -> Result<partition::PartStats, PartitionError> {
    let mut views: Vec<(&mut Mesh, &mut Interface)> = parts.iter_mut().map(|(m, i)| (m, i)).collect();
    partition::refine_parts(&mut views)
}

/// The parts of `m` for `part_of`, ranks 0..parts (some may be empty).
fn split(m: &Mesh, part_of: &[u32], parts: u32) -> Vec<Part> {
    (0..parts).map(|r| partition::extract(m, part_of, r).unwrap()).collect()
}

/// Marks in each part the triangles whose centroid `chosen` picks (the
/// same rule on the whole mesh gives the same set).
fn mark_where(parts: &mut [Part], chosen: &dyn Fn([f64; 2]) -> bool) {
    for (m, _) in parts.iter_mut() {
        let marks: Vec<u32> = (0..m.num_triangles() as u32).filter(|&t| chosen(centroid(m, t))).collect();
        m.mark(&marks).unwrap();
    }
}

/// Every part valid, interfaces matching on both sides, each id at one
/// position, and the union equal to `serial`.
fn check_against(serial: &Mesh, parts: &[Part]) {
    let mut sides: HashMap<([u64; 2], [u32; 2]), usize> = HashMap::new();
    for (m, i) in parts {
        m.verify().unwrap();
        i.verify(m).unwrap();
        // A part is a valid mesh for the caller too: rebuilt from its own
        // arrays (fragmented parts touch themselves at many vertices).
        let triangles: Vec<[u32; 3]> = m.triangles().collect();
        let again = Mesh::from_triangles(m.vertices().to_vec(), &triangles);
        assert!(again.is_ok(), "part {} is refused: {:?}", i.rank(), again.err());
        let ids = i.global_ids();
        for e in i.shared_edges() {
            let g = [ids[e.vertices[0] as usize], ids[e.vertices[1] as usize]];
            assert!(g[0] < g[1], "shared edges list the smaller id first");
            let ranks = [i.rank().min(e.rank), i.rank().max(e.rank)];
            *sides.entry((g, ranks)).or_default() += 1;
        }
    }
    for ((g, r), n) in &sides {
        assert_eq!(*n, 2, "edge {g:?} between ranks {r:?} is listed on {n} side(s)");
    }
    let views: Vec<(&Mesh, &Interface)> = parts.iter().map(|(m, i)| (m, i)).collect();
    // merge fails if one id has two positions.
    let union = partition::merge(&views).unwrap();
    union.verify().unwrap();
    assert_eq!(union.num_vertices(), serial.num_vertices(), "a vertex has two ids, or two vertices one");
    assert_eq!(canonical(&union), canonical(serial));
}

/// Serial and partitioned refinement of the marks `chosen` picks, `steps`
/// times in a row (the rule shrinks with the step).
fn compare(m: Mesh, parts: u32, how: Cut, seed: u64, steps: usize, chosen: &dyn Fn(usize, [f64; 2]) -> bool) {
    let part_of = cut(&m, parts, how, seed);
    let mut pieces = split(&m, &part_of, parts);
    let mut serial = m;
    for step in 0..steps {
        let marks: Vec<u32> =
            (0..serial.num_triangles() as u32).filter(|&t| chosen(step, centroid(&serial, t))).collect();
        serial.mark(&marks).unwrap();
        serial.refine();
        mark_where(&mut pieces, &|c| chosen(step, c));
        let stats = refine(&mut pieces).unwrap();
        assert_eq!(stats.bisections, serial.num_triangles() - serial.previous_num_triangles());
        check_against(&serial, &pieces);
    }
}

fn disc(c: [f64; 2], r: f64) -> impl Fn(usize, [f64; 2]) -> bool {
    move |step, p| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) < (r / (1 + step) as f64).powi(2)
}

#[test]
fn a_disc_over_strips_in_three_steps() {
    let m = with_markers(generate::random_delaunay(400, 3), 1);
    compare(m, 4, Cut::Strips, 0, 3, &disc([0.3, 0.6], 0.3));
}

#[test]
fn random_fragments_and_every_triangle_marked() {
    let m = with_markers(generate::jittered_grid(14, 5), 2);
    compare(m, 5, Cut::Random, 9, 2, &|_, _| true);
}

#[test]
fn one_lepp_across_every_part() {
    // A fan whose Lepp runs from the smallest triangle to the largest: cut
    // in strips, every part refines because of one mark in the first.
    let m = generate::single_lepp_fan(4.0, 40, 1.15);
    let part_of = cut(&m, 6, Cut::Sectors, 0);
    let first = (0..m.num_triangles() as u32).min_by(|&a, &b| area(&m, a).total_cmp(&area(&m, b))).unwrap();
    let mut serial = m.clone();
    serial.mark(&[first]).unwrap();
    serial.refine();
    let mut pieces = split(&m, &part_of, 6);
    let target = centroid(&m, first);
    mark_where(&mut pieces, &|c| c == target);
    let stats = refine(&mut pieces).unwrap();
    check_against(&serial, &pieces);
    assert!(stats.rounds >= 2, "the Lepp crosses parts: {stats:?}");
    let marked_parts = pieces.iter().filter(|(m, _)| m.num_triangles() > 0).count();
    let refined = pieces.iter().filter(|(m, _)| m.num_triangles() > m.previous_num_triangles()).count();
    assert!(refined >= 2, "{refined} of {marked_parts} parts refined: {stats:?}");
}

fn area(m: &Mesh, t: u32) -> f64 {
    let p = m.points(t);
    ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])).abs()
}

#[test]
fn marks_only_along_the_interface_and_an_empty_rank() {
    let m = with_markers(generate::right_isosceles_grid(12), 4);
    // Rank 3 gets no triangle at all.
    let part_of = cut(&m, 3, Cut::Strips, 0);
    let mut pieces = split(&m, &part_of, 4);
    assert_eq!(pieces[3].0.num_triangles(), 0);
    let on_interface: Vec<u32> = (0..m.num_triangles() as u32)
        .filter(|&t| m.neighbors(t).iter().any(|&n| n != lepp::NONE && part_of[n as usize] != part_of[t as usize]))
        .collect();
    let mut serial = m.clone();
    serial.mark(&on_interface).unwrap();
    serial.refine();
    let chosen: Vec<[f64; 2]> = on_interface.iter().map(|&t| centroid(&m, t)).collect();
    mark_where(&mut pieces, &|c| chosen.contains(&c));
    refine(&mut pieces).unwrap();
    check_against(&serial, &pieces);
}

#[test]
fn a_part_without_marks_refines_for_its_neighbours() {
    let m = generate::random_delaunay(300, 8);
    let part_of = cut(&m, 2, Cut::Strips, 0);
    let mut pieces = split(&m, &part_of, 2);
    // Marks in part 0 only, next to the interface.
    let marks: Vec<u32> = (0..m.num_triangles() as u32)
        .filter(|&t| {
            part_of[t as usize] == 0 && m.neighbors(t).iter().any(|&n| n != lepp::NONE && part_of[n as usize] == 1)
        })
        .collect();
    let mut serial = m.clone();
    serial.mark(&marks).unwrap();
    serial.refine();
    let chosen: Vec<[f64; 2]> = marks.iter().map(|&t| centroid(&m, t)).collect();
    mark_where(&mut pieces, &|c| chosen.contains(&c));
    assert_eq!(pieces[1].0.num_marked(), 0);
    let stats = refine(&mut pieces).unwrap();
    check_against(&serial, &pieces);
    assert!(pieces[1].0.num_triangles() > pieces[1].0.previous_num_triangles(), "{stats:?}");
    assert!(stats.splits_received > 0);
}

#[test]
fn slivers_and_ties() {
    // Every edge length repeats on the lattice, and the strip is all slivers.
    compare(generate::equilateral_lattice(10), 3, Cut::Sectors, 0, 2, &disc([0.4, 0.3], 0.35));
    compare(generate::sliver_strip(30, 0.01), 4, Cut::Random, 3, 2, &|s, c| c[0] < 0.5 / (1 + s) as f64);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn any_partition_gives_the_serial_mesh(
        n in 20usize..300,
        seed in 0u64..1000,
        parts in 1u32..7,
        how in prop_oneof![Just(Cut::Random), Just(Cut::Strips), Just(Cut::Sectors)],
        density in 1usize..8,
    ) {
        let m = with_markers(generate::random_delaunay(n, seed), seed);
        let mut rng = Rng::new(seed ^ 77);
        let keys: Vec<u64> = (0..m.num_triangles()).map(|_| rng.next_u64()).collect();
        let threshold = u64::MAX / 8 * density as u64;
        // Marks decided per centroid by a hash of its bits: the same set on
        // both sides, scattered over the mesh.
        let pick = move |_: usize, c: [f64; 2]| {
            let h = c[0].to_bits().wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ c[1].to_bits().rotate_left(29);
            (h.wrapping_mul(0xbf58_476d_1ce4_e5b9) ^ keys.len() as u64) < threshold
        };
        compare(m, parts, how, seed, 2, &pick);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Garbage among a neighbour's messages (ids of the part, of no part,
    /// halves of edges, swapped pairs) with one bad entry is refused whole:
    /// the step is as it was, and abandoned its marks are pending again, so
    /// the next step gives the serial mesh.
    #[test]
    fn hostile_messages_are_refused_whole(
        seed in 0u64..1000,
        junk in proptest::collection::vec((0u8..4, 0usize..64), 0..12),
    ) {
        let m = generate::random_delaunay(120, seed);
        let part_of = cut(&m, 2, Cut::Strips, 0);
        let mut pieces = split(&m, &part_of, 2);
        let mut serial = m.clone();
        serial.mark_all();
        serial.refine();
        mark_where(&mut pieces, &|_| true);
        let (m0, i0) = &mut pieces[0];
        let marked = m0.num_marked();
        i0.begin(m0).unwrap();
        let ids = i0.global_ids().to_vec();
        let shared = i0.shared_edges();
        let pick = |k: usize| ids[k % ids.len()];
        let mut list: Vec<[u64; 2]> = junk
            .iter()
            .map(|&(kind, k)| match kind {
                0 => [pick(k), pick(k + 1)],
                1 if !shared.is_empty() => {
                    let e = shared[k % shared.len()];
                    let [a, b] = e.vertices.map(|v| ids[v as usize]);
                    [b, a]
                }
                2 if !shared.is_empty() => {
                    let e = shared[k % shared.len()];
                    let [a, b] = e.vertices.map(|v| ids[v as usize]);
                    [a, partition::midpoint_id(a, b)]
                }
                _ => [pick(k), 1 << 62],
            })
            .collect();
        list.push([u64::MAX, u64::MAX - 1]);
        prop_assert!(i0.accept(m0, 1, &list).is_err());
        i0.abandon(m0);
        prop_assert_eq!(m0.num_marked(), marked);
        refine(&mut pieces).unwrap();
        check_against(&serial, &pieces);
    }
}

/// Everything a caller reads back from the parts, hashed: arrays, parents,
/// global ids, shared edges.
fn hash_parts(parts: &[Part]) -> u64 {
    let mut h = hash::Fnv::new();
    for (m, i) in parts {
        h.mesh(m);
        for &g in i.global_ids() {
            h.u(g);
        }
        for e in i.shared_edges() {
            h.u(u64::from(e.vertices[0]) << 32 | u64::from(e.vertices[1]));
            h.u(u64::from(e.rank));
        }
    }
    h.0
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Threads change nothing: every part's arrays are the same for 1, 2, 3
    /// and 8 threads, over two steps.
    #[test]
    fn any_thread_count_gives_the_same_arrays(
        n in 50usize..400,
        seed in 0u64..1000,
        parts in 2u32..9,
        how in prop_oneof![Just(Cut::Random), Just(Cut::Strips), Just(Cut::Sectors)],
    ) {
        let m = with_markers(generate::random_delaunay(n, seed), seed);
        let part_of = cut(&m, parts, how, seed);
        let mut hashes = Vec::new();
        for threads in [1, 2, 3, 8] {
            let mut pieces = split(&m, &part_of, parts);
            for step in 0..2 {
                mark_where(&mut pieces, &|c| (c[0] * 7.0 + c[1] * 3.0 + step as f64).sin() > 0.3);
                let mut views: Vec<(&mut Mesh, &mut Interface)> = pieces.iter_mut().map(|(m, i)| (m, i)).collect();
                partition::refine_parts_threaded(&mut views, threads).unwrap();
            }
            hashes.push(hash_parts(&pieces));
        }
        prop_assert!(hashes.iter().all(|&h| h == hashes[0]), "{:?}", hashes);
    }
}

fn square_parts() -> Vec<Part> {
    let m = generate::right_isosceles_grid(4);
    let part_of = cut(&m, 2, Cut::Strips, 0);
    split(&m, &part_of, 2)
}

/// A `part_of` of the wrong length is named as what it is: one part per
/// triangle (it was reported as global ids for vertices).
#[test]
fn a_wrong_length_part_of_is_named() {
    let m = generate::right_isosceles_grid(4);
    assert_eq!(m.num_triangles(), 32);
    for n in [31, 33, 25] {
        let err = partition::extract(&m, &vec![0; n], 0).unwrap_err();
        assert!(!matches!(err, PartitionError::IdCount { .. }), "{err:?}");
        assert_eq!(err.to_string(), format!("part_of has {n} entries for 32 triangles (one part per triangle)"));
    }
}

#[test]
fn bad_interfaces_are_named() {
    let (m, i) = partition::extract(&generate::right_isosceles_grid(4), &[0; 32], 0).unwrap();
    assert!(i.shared_edges().is_empty());
    let ids: Vec<u64> = (0..m.num_vertices() as u64).collect();
    let mut repeated = ids.clone();
    repeated[7] = 3;
    let err = Interface::new(&m, 0, repeated, &[]).unwrap_err();
    assert_eq!(err, PartitionError::RepeatedId { id: 3, vertices: [3, 7] });
    assert!(err.to_string().contains("vertices 3 and 7"));
    let err = Interface::new(&m, 0, ids[1..].to_vec(), &[]).unwrap_err();
    assert!(matches!(err, PartitionError::IdCount { .. }));
    // Vertex 0 to 1 is on the boundary of the grid; 0 to 6 is a diagonal (interior).
    let (a, b) = boundary_pair(&m);
    let own = Interface::new(&m, 2, ids.clone(), &[SharedEdge { vertices: [a, b], rank: 2 }]).unwrap_err();
    assert!(matches!(own, PartitionError::OwnRank { position: 0, rank: 2 }));
    let twice = [SharedEdge { vertices: [a, b], rank: 1 }, SharedEdge { vertices: [b, a], rank: 1 }];
    let err = Interface::new(&m, 0, ids.clone(), &twice).unwrap_err();
    assert!(matches!(err, PartitionError::EdgeListedTwice { positions: [0, 1], .. }));
    let inner = interior_pair(&m);
    let err = Interface::new(&m, 0, ids.clone(), &[SharedEdge { vertices: inner, rank: 1 }]).unwrap_err();
    assert!(matches!(err, PartitionError::NotBoundaryEdge { position: 0, .. }), "{err}");
    let far = SharedEdge { vertices: [a, 99], rank: 1 };
    let err = Interface::new(&m, 0, ids, &[far]).unwrap_err();
    assert!(matches!(err, PartitionError::VertexOutOfRange { vertex: 99, .. }));
}

fn boundary_pair(m: &Mesh) -> (u32, u32) {
    m.boundary_edges().first().map(|(e, _)| (e[0], e[1])).unwrap()
}

fn interior_pair(m: &Mesh) -> [u32; 2] {
    let t = (0..m.num_triangles() as u32).find(|&t| m.neighbors(t)[0] != lepp::NONE).unwrap();
    let v = m.triangle(t);
    [v[1], v[2]]
}

#[test]
fn bad_messages_change_nothing() {
    let mut parts = square_parts();
    let (m, i) = &mut parts[0];
    i.begin(m).unwrap();
    let shared = i.shared_edges();
    let g = i.global_ids();
    let e = shared[0];
    let real = [g[e.vertices[0] as usize], g[e.vertices[1] as usize]];
    // From a rank it is not shared with, and an edge that is not shared.
    let err = i.accept(m, 5, &[real]).unwrap_err();
    assert!(matches!(err, PartitionError::NotShared { from: 5, position: 0, .. }), "{err}");
    let err = i.accept(m, 1, &[real, [real[0], 1 << 40]]).unwrap_err();
    assert!(matches!(err, PartitionError::NotShared { position: 1, .. }));
    assert!(!i.has_work(), "a refused list accepts nothing");
    assert_eq!(i.accept(m, 1, &[[real[1], real[0]]]).unwrap(), 1);
    assert!(matches!(i.end(m), Err(PartitionError::WorkPending { edges: 1, .. })));
    i.refine_round(m).unwrap();
    i.end(m).unwrap();
    m.verify().unwrap();
    // Refining the part alone leaves the interface stale: caught.
    m.mark_all();
    m.refine();
    assert!(matches!(i.begin(m), Err(PartitionError::MeshChanged { .. })));
    assert!(matches!(i.refine_round(m), Err(PartitionError::NoStep)));
}

#[test]
fn merging_catches_an_id_at_two_places() {
    let mut parts = square_parts();
    let (m1, i1) = &parts[1];
    let mut ids = i1.global_ids().to_vec();
    let shared = i1.shared_edges();
    // Swap the ids of an interface vertex and one inside part 1.
    let on = shared[0].vertices[0] as usize;
    let off = (0..ids.len()).find(|&v| !shared.iter().any(|e| e.vertices.contains(&(v as u32)))).unwrap();
    ids.swap(on, off);
    let bad = Interface::new(m1, 1, ids, &[]).unwrap();
    let views = [(&parts[0].0, &parts[0].1), (&parts[1].0, &bad)];
    let err = partition::merge(&views).unwrap_err();
    assert!(matches!(err, PartitionError::IdAtTwoPositions { .. } | PartitionError::NotAMesh(_)), "{err}");
    parts.truncate(1);
}

#[test]
fn the_driver_checks_ranks() {
    let mut parts = square_parts();
    parts.swap(0, 1);
    assert_eq!(refine(&mut parts).unwrap_err(), PartitionError::RankMismatch { expected: 0, found: 1 });
    // A part whose neighbour is missing from the driver.
    let m = generate::random_delaunay(200, 1);
    let mut one = vec![partition::extract(&m, &cut(&m, 2, Cut::Random, 1), 0).unwrap()];
    one[0].0.mark_all();
    assert!(matches!(refine(&mut one), Err(PartitionError::NoSuchRank { rank: 1, .. })));
}
