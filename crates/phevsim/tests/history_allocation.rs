//! Recording into a preallocated history never allocates: a counting
//! global allocator watches a whole 1369 s run at a 10 ms control tick.

// A global allocator needs `unsafe impl`; this test target alone allows it.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use phevsim::results::History;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: forwards the caller's layout to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: as for `alloc` and `dealloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn recording_a_whole_run_does_not_allocate() {
    let names = [
        "time_s",
        "speed_mps",
        "engine_speed_radps",
        "battery_soc",
        "fuel_kg",
    ];
    let mut history = History::new(&names, 1369.0, 0.1).expect("valid names");
    let values = [0.0; 4];
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut kept = 0;
    for tick in 0..=136_900u32 {
        if history.record(f64::from(tick) * 0.01, &values) {
            kept += 1;
        }
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations while recording");
    assert_eq!(kept, 13_691, "one row per 0.1 s over 1369 s");
}
