//! Structs that begin with `size_t size`: how lepp reads and writes the
//! layout an older caller was compiled with.

use crate::errors::{fail, Res};
use crate::status::LeppStatus;
use crate::types::{
    LeppBudget, LeppCoarsenStats, LeppPartStats, LeppQuality, LeppQualityParams, LeppQualityStats, LeppRefineStats,
    LeppTetQuality, LeppTetRefineStats,
};

/// A struct whose first field is `size_t size` and which only ever grows by
/// appending fields. A caller compiled against an older header passes the
/// older, smaller size: lepp reads and writes only that many bytes.
pub(crate) trait Versioned: Copy {
    /// Sizes of the earlier published layouts, also accepted.
    const OLDER_SIZES: &'static [usize] = &[];
}

impl Versioned for LeppRefineStats {
    // 0.1.0: up to `after`.
    const OLDER_SIZES: &'static [usize] = &[std::mem::offset_of!(LeppRefineStats, stop)];
}
impl Versioned for LeppQualityStats {
    // 0.1.0: up to `complete`.
    const OLDER_SIZES: &'static [usize] = &[std::mem::offset_of!(LeppQualityStats, stop)];
}
impl Versioned for LeppQuality {}
impl Versioned for LeppCoarsenStats {}
impl Versioned for LeppPartStats {}
// Never grows: `lepp_quality_params_default()` writes it whole, and cannot know
// the size an older caller allocated. New parameters get new arguments.
impl Versioned for LeppQualityParams {}
impl Versioned for LeppBudget {}
impl Versioned for LeppTetRefineStats {}
impl Versioned for LeppTetQuality {}

/// Checks the `size` field of a caller's versioned struct (before anything
/// is done: see [`LeppRefineStats`]); returns how many bytes of it lepp may
/// read or write.
///
/// # Safety
/// `p` points to a struct whose first field is `size_t size`, at least `size`
/// bytes long.
pub(crate) unsafe fn check_versioned<T: Versioned>(p: *const T, arg: &str, type_name: &str) -> Res<usize> {
    if !p.is_aligned() {
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("{arg} is not aligned"));
    }
    let size = p.cast::<usize>().read();
    if size < std::mem::size_of::<T>() && !T::OLDER_SIZES.contains(&size) {
        return fail(
            LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
            format!("{arg}->size is {size}; set it to sizeof({type_name}) = {}", std::mem::size_of::<T>()),
        );
    }
    Ok(size.min(std::mem::size_of::<T>()))
}

/// Writes the first `size` bytes of `value` (its `size` field set to `size`).
///
/// # Safety
/// `size` came from [`check_versioned`] on `p`.
pub(crate) unsafe fn write_versioned<T: Versioned>(p: *mut T, value: T, size: usize) {
    // Bytes, not a typed copy: a caller's older layout is a prefix of `T`.
    std::ptr::copy_nonoverlapping((&value as *const T).cast::<u8>(), p.cast::<u8>(), size);
    p.cast::<usize>().write(size);
}

/// The caller's struct over `defaults`: the fields its `size` covers.
///
/// # Safety
/// `size` came from [`check_versioned`] on `p`.
pub(crate) unsafe fn read_versioned<T: Versioned>(p: *const T, defaults: T, size: usize) -> T {
    let mut value = defaults;
    std::ptr::copy_nonoverlapping(p.cast::<u8>(), (&mut value as *mut T).cast::<u8>(), size);
    value
}
