//! The caller's pointers: every read and write of C memory goes through
//! these small functions, which check for NULL and alignment first. No
//! reference to caller memory outlives a call, and outputs are written with
//! raw pointer writes, so overlapping output arguments are not undefined
//! behaviour on the Rust side.

use std::ffi::{c_char, CStr};
use std::ptr::NonNull;

/// A pointer that is not NULL and is aligned for `T`.
pub(crate) fn checked<T>(p: *const T) -> Option<NonNull<T>> {
    if p.is_null() || !p.is_aligned() {
        None
    } else {
        NonNull::new(p.cast_mut())
    }
}

/// Reads `N` consecutive values; `None` for a NULL or misaligned pointer.
///
/// # Safety
///
/// `p` is NULL, or points to `N` initialised values of `T` valid for reads.
pub(crate) unsafe fn read<T: Copy, const N: usize>(p: *const T) -> Option<[T; N]> {
    let p = checked(p)?;
    // SAFETY: non-NULL and aligned (checked); valid for `N` reads (caller).
    Some(unsafe { p.cast::<[T; N]>().read() })
}

/// An output pointer, checked for NULL and alignment (and not written yet:
/// writing through it is [`write`]).
pub(crate) fn out<T>(p: *mut T) -> Option<NonNull<T>> {
    checked(p.cast_const())
}

/// Writes `N` consecutive values through a checked output pointer.
///
/// # Safety
///
/// `p` comes from [`out`] on a pointer to `N` values of `T` valid for writes.
pub(crate) unsafe fn write<T: Copy, const N: usize>(p: NonNull<T>, v: [T; N]) {
    // SAFETY: non-NULL and aligned (checked by `out`); valid for `N` writes (caller).
    unsafe { p.cast::<[T; N]>().write(v) }
}

/// Writes the `i`-th element of a checked output array.
///
/// # Safety
///
/// `p` comes from [`out`] on a pointer to at least `i + 1` values of `T`
/// valid for writes.
pub(crate) unsafe fn write_at<T: Copy>(p: NonNull<T>, i: usize, v: T) {
    // SAFETY: in bounds of the caller's array (caller), aligned (checked).
    unsafe { p.add(i).write(v) }
}

/// A NUL-terminated string; `None` for NULL.
///
/// # Safety
///
/// `p` is NULL, or points to a NUL-terminated string valid for reads that
/// is not modified during the call.
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL, NUL-terminated and valid for reads (caller).
        Some(unsafe { CStr::from_ptr(p) })
    }
}

/// A shared reference to the caller's object; `None` for NULL or misaligned.
///
/// # Safety
///
/// `p` is NULL, or points to a live `T` that nobody mutates during `'a`.
pub(crate) unsafe fn shared<'a, T>(p: *const T) -> Option<&'a T> {
    let p = checked(p)?;
    // SAFETY: non-NULL, aligned, live and not mutated (caller).
    Some(unsafe { p.as_ref() })
}

/// Writes `message` into the caller's buffer of `len` bytes, truncated at a
/// character boundary to `len − 1` bytes and NUL-terminated. Nothing is
/// written when `buf` is NULL or `len` is 0.
///
/// # Safety
///
/// `buf` is NULL, or valid for writes of `len` bytes.
pub(crate) unsafe fn write_message(buf: *mut c_char, len: usize, message: &str) {
    if buf.is_null() || len == 0 {
        return;
    }
    let mut n = message.len().min(len - 1);
    while !message.is_char_boundary(n) {
        n -= 1;
    }
    // SAFETY: `n + 1 <= len` bytes, valid for writes (caller); the source is
    // a different allocation (a Rust string), so they do not overlap.
    unsafe {
        std::ptr::copy_nonoverlapping(message.as_ptr().cast::<c_char>(), buf, n);
        buf.add(n).write(0);
    }
}
