//! The caller's arrays: checked slices over input pointers, and output
//! buffers written only once the whole call is known to succeed.

use crate::errors::{fail, Res};
use crate::status::LeppStatus;
use lepp_core::mesh::MAX_ENTITIES;
use std::mem::MaybeUninit;

/// `len` elements the caller passed in (NULL is fine when `len` is 0).
///
/// # Safety
/// A non-NULL `p` points to `len` readable elements.
pub(crate) unsafe fn input<'a, T>(p: *const T, len: usize, arg: &str) -> Res<&'a [T]> {
    if len == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, format!("{arg} is NULL but {len} entries were announced"));
    }
    if !p.is_aligned() {
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("{arg} is not aligned for its element type"));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>() {
        return fail(LeppStatus::LEPP_ERR_TOO_LARGE, format!("{arg}: {len} entries cannot be addressed"));
    }
    Ok(std::slice::from_raw_parts(p, len))
}

/// `count` entities of `per` elements each, checked against an input count
/// given in entities; returns the flat slice.
///
/// # Safety
/// As [`input`], for `count * per` elements.
pub(crate) unsafe fn input_entities<'a, T>(
    p: *const T,
    count: usize,
    per: usize,
    arg: &str,
    what: &str,
) -> Res<&'a [T]> {
    if count > MAX_ENTITIES {
        return fail(
            LeppStatus::LEPP_ERR_TOO_LARGE,
            format!("{count} {what} exceed the limit of 2147483647 (32-bit signed indices)"),
        );
    }
    input(p, count * per, arg)
}

/// The output buffer for `count` entities of `per` elements each, given
/// `capacity` entities: NULL is fine when there is nothing to write.
///
/// # Safety
/// A non-NULL `p` points to `capacity * per` writable elements.
pub(crate) unsafe fn output<'a, T>(
    p: *mut T,
    capacity: usize,
    count: usize,
    per: usize,
    arg: &str,
    what: &str,
) -> Res<&'a mut [MaybeUninit<T>]> {
    if count == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, format!("{arg} is NULL"));
    }
    if capacity < count {
        return fail(
            LeppStatus::LEPP_ERR_BUFFER_TOO_SMALL,
            format!(
                "capacity {capacity} is less than the {count} {what} of the mesh ({arg} needs {} entries)",
                count * per
            ),
        );
    }
    if !p.is_aligned() {
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("{arg} is not aligned for its element type"));
    }
    Ok(std::slice::from_raw_parts_mut(p.cast::<MaybeUninit<T>>(), count * per))
}

/// Fills `dst` with `K` values per triangle, triangle by triangle.
pub(crate) fn per_triangle<T, const K: usize>(dst: &mut [MaybeUninit<T>], mut values: impl FnMut(u32) -> [T; K]) {
    for (t, d) in dst.chunks_exact_mut(K).enumerate() {
        for (d, v) in d.iter_mut().zip(values(t as u32)) {
            d.write(v);
        }
    }
}
