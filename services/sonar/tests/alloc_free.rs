//! Per-ping processing must not allocate. A counting allocator watches this
//! thread while pings go through; nothing here is timed.
//!
//! The allocator needs `unsafe impl GlobalAlloc`; it only forwards to the
//! system allocator, and lives in this test binary alone.
#![allow(unsafe_code)]

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::{pool_with_ring, Rand};
use oberon_sonar::synth::{synth_ping, Pose};
use oberon_sonar::{Ping, ProcessingConfig, ScanConfig, ScanHead, SonarProcessor, SynthConfig};

struct Counting;

thread_local! {
    static WATCHING: Cell<bool> = const { Cell::new(false) };
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards every call unchanged to `System`; the bookkeeping only
// touches const-initialised thread locals, which do not allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHING.with(Cell::get) {
            ALLOCS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if WATCHING.with(Cell::get) {
            ALLOCS.with(|a| a.set(a.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn synthesis_and_processing_do_not_allocate_per_ping() {
    let world = pool_with_ring(25.0, 10.0, 6.0);
    let pose = Pose {
        x: 24.0,
        y: 9.0,
        psi: 0.3,
    };
    let scan_cfg = ScanConfig::default();
    let synth_cfg = SynthConfig::default();
    let mut head = ScanHead::new(&scan_cfg).expect("defaults");
    let mut proc = SonarProcessor::new(&ProcessingConfig::default()).expect("defaults");
    let mut rng = Rand::seeded(5);
    let mut bins = vec![0u8; scan_cfg.bins];
    let mut landmarks = 0u32;
    let mut returns = 0u32;

    WATCHING.with(|w| w.set(true));
    // Ten turns: 4000 pings through synthesis, principal return and landmarks.
    for i in 0..(10 * head.pings_per_scan()) {
        let bearing = oberon_sonar::scan::units_to_rad(head.advance());
        synth_ping(
            &world,
            &pose,
            bearing,
            scan_cfg.max_range_m,
            &synth_cfg,
            &mut rng,
            &mut bins,
        );
        let ping = Ping {
            stamp_ns: i as u64,
            bearing,
            max_range_m: scan_cfg.max_range_m,
            bins: &bins,
            heading: pose.psi,
            heading_sigma: 0.0,
        };
        if proc.process(&ping, |_| landmarks += 1).is_some() {
            returns += 1;
        }
    }
    WATCHING.with(|w| w.set(false));

    assert_eq!(ALLOCS.with(Cell::get), 0, "allocations while processing");
    assert!(returns > 0);
    assert!(landmarks >= 50, "{landmarks} landmarks in ten turns");
}
