//! A counting global allocator, for `cojump bench --train`'s memory per env.
//!
//! The `cojump` binary installs [`CountingAlloc`] as its `#[global_allocator]`; it forwards
//! every call to the system allocator and keeps the live heap bytes in one relaxed atomic
//! (one `fetch_add` per allocation, nothing else). Code linked without it (the library's own
//! unit tests) sees [`is_counting`] false and reports no memory figure.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static LIVE: AtomicUsize = AtomicUsize::new(0);
static SEEN: AtomicBool = AtomicBool::new(false);

/// The system allocator, counting live heap bytes.
#[derive(Debug, Default, Clone, Copy)]
pub struct CountingAlloc;

impl CountingAlloc {
    #[inline]
    fn add(n: usize) {
        LIVE.fetch_add(n, Ordering::Relaxed);
    }
    #[inline]
    fn sub(n: usize) {
        LIVE.fetch_sub(n, Ordering::Relaxed);
    }
}

// SAFETY: every method forwards to `System` with the caller's arguments unchanged; the
// counters are plain atomics that never touch the memory.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        // SAFETY: forwarded contract.
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            Self::add(l.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        // SAFETY: forwarded contract.
        let p = unsafe { System.alloc_zeroed(l) };
        if !p.is_null() {
            Self::add(l.size());
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        Self::sub(l.size());
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded contract.
        let q = unsafe { System.realloc(p, l, new_size) };
        if !q.is_null() {
            Self::add(new_size);
            Self::sub(l.size());
        }
        q
    }
}

/// Marks the counter as live: the binary calls this once at start, after installing
/// [`CountingAlloc`].
pub fn mark_installed() {
    SEEN.store(true, Ordering::Relaxed);
}

/// Whether this process counts its allocations ([`mark_installed`] was called).
pub fn is_counting() -> bool {
    SEEN.load(Ordering::Relaxed)
}

/// Live heap bytes now (`None` without the counting allocator).
pub fn live_bytes() -> Option<usize> {
    is_counting().then(|| LIVE.load(Ordering::Relaxed))
}
