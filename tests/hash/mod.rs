//! FNV-1a over everything a caller can read back from a mesh, shared by the
//! tests that compare outputs (golden hashes, determinism).

use lepp::Mesh;

/// FNV-1a, fed field by field.
pub struct Fnv(pub u64);

impl Fnv {
    pub fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    pub fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 = (self.0 ^ u64::from(x)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    pub fn u(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn f(&mut self, x: f64) {
        self.u(x.to_bits());
    }
    pub fn mesh(&mut self, m: &Mesh) {
        self.u(m.num_vertices() as u64);
        self.u(m.num_triangles() as u64);
        for p in m.vertices() {
            self.f(p[0]);
            self.f(p[1]);
        }
        for v in 0..m.num_vertices() as u32 {
            for x in m.vertex_parents(v) {
                self.u(u64::from(x));
            }
        }
        for t in 0..m.num_triangles() as u32 {
            for x in m.triangle(t).into_iter().chain(m.neighbors(t)) {
                self.u(u64::from(x));
            }
            for x in m.edge_markers(t) {
                self.u(x as u64);
            }
            self.u(m.triangle_marker(t) as u64);
            self.u(u64::from(m.triangle_parent(t)));
            for i in 0..3 {
                self.u(u64::from(m.is_constrained(t, i)));
            }
        }
        self.u(m.previous_num_triangles() as u64);
        self.u(m.previous_num_vertices() as u64);
    }
}

/// The hash of every array of `m`.
// Each test crate compiles this module; golden.rs feeds an Fnv itself.
#[allow(dead_code)]
pub fn of(m: &Mesh) -> u64 {
    let mut h = Fnv::new();
    h.mesh(m);
    h.0
}
