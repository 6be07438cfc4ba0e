//! The steady cycle allocates nothing (issue 13): once a scene's contacts
//! are found and the stage buffers are sized, cycles that need no new
//! search take no memory from the allocator, on one thread and on two
//! (the parallel force and motion passes). Allocations are counted by a
//! global allocator of this test binary; the cost of parsing a command
//! cancels between a short and a long `model cycle`. One test only, so no
//! other test's thread allocates meanwhile.

mod common;

use common::{eval_f64, run, session};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call is passed on to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract is System's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Allocations of `model cycle {long}` less those of `model cycle {short}`.
fn extra_allocations(s: &rpfc::script::Session, short: u64, long: u64) -> u64 {
    let count = |n: u64| {
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        run(s, &format!("model cycle {n}"));
        ALLOCATIONS.load(Ordering::Relaxed) - before
    };
    let a = count(short);
    let b = count(long);
    b.saturating_sub(a)
}

#[test]
fn steady_cycles_allocate_nothing_on_one_and_two_threads() {
    let bed = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/benches/data/settled-base-n10000.xyr"
    );
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let extra = pool.install(|| {
            let s = session();
            // The peer bed: settled, so no disc moves half the search margin
            // within these cycles (no new search); 22 000 contacts and
            // 10 000 discs, above the thresholds of the parallel passes.
            run(
                &s,
                &format!(
                    "model new\nmodel domain extent 0 0.21 -0.01 0.26 condition periodic stop\n\
                     contact cmat default model hooke property kn 1e6 ks 2.857e5 \
                     gamma_n 1e4 gamma_s 5e3 fric 0.5\n\
                     wall create vertices -0.01 0 0.22 0\n\
                     ball import file '{bed}'\nball attribute density 2650\n\
                     model gravity 0 -9.81\nmodel mechanical timestep fix 5e-6\nmodel cycle 20"
                ),
            );
            assert_eq!(eval_f64(&s, "ball.num()"), 10000.0);
            assert!(eval_f64(&s, "contact.num_active()") > 15000.0);
            extra_allocations(&s, 2, 42)
        });
        assert_eq!(
            extra, 0,
            "{threads} thread(s): 40 more cycles allocated {extra} times"
        );
    }
}
