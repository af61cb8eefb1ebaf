//! Linking tetrahedra across their faces: an open-addressing table from a
//! face's three vertices (sorted) to the first (tetrahedron, local face)
//! seen, so that building is O(n) expected.

/// Corners of face `i` (the face opposite corner `i`), in an order that is
/// counter-clockwise seen from outside a positive tetrahedron.
pub(crate) const FACE_CORNERS: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/// The sorted vertex triple of face `i` of corners `v`.
#[inline]
pub(super) fn face_key(v: &[u32; 4], i: usize) -> [u32; 3] {
    let mut k = FACE_CORNERS[i].map(|c| v[c]);
    k.sort_unstable();
    k
}

/// Face keys to the first (tetrahedron, local face) that had them.
pub(super) struct FaceTable {
    slots: Vec<([u32; 3], u32, u8)>,
    mask: usize,
}

const EMPTY: u32 = u32::MAX;

impl FaceTable {
    pub(super) fn with_capacity(n: usize) -> FaceTable {
        let size = (2 * n).next_power_of_two().max(16);
        FaceTable { slots: vec![([EMPTY; 3], 0, 0); size], mask: size - 1 }
    }

    #[inline]
    fn slot_of(&self, k: &[u32; 3]) -> usize {
        // A multiplicative mix of the three ids (Fibonacci hashing).
        let h = (u64::from(k[0]).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ u64::from(k[1]).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
            ^ u64::from(k[2]).wrapping_mul(0x1656_67B1_9E37_79F9))
        .rotate_left(29);
        (h as usize) & self.mask
    }

    /// The entry of `key`, if any.
    pub(super) fn get(&self, key: &[u32; 3]) -> Option<(u32, u8)> {
        let mut s = self.slot_of(key);
        loop {
            let (k, u, j) = self.slots[s];
            if k[0] == EMPTY {
                return None;
            }
            if k == *key {
                return Some((u, j));
            }
            s = (s + 1) & self.mask;
        }
    }

    /// The entry of `key` if one was there, else records `(t, i)` for it
    /// and returns `None`.
    pub(super) fn insert_or_get(&mut self, key: [u32; 3], t: u32, i: u8) -> Option<(u32, u8)> {
        let mut s = self.slot_of(&key);
        loop {
            let (k, u, j) = self.slots[s];
            if k[0] == EMPTY {
                self.slots[s] = (key, t, i);
                return None;
            }
            if k == key {
                return Some((u, j));
            }
            s = (s + 1) & self.mask;
        }
    }
}
