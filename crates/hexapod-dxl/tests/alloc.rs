//! A steady control tick (`write` + `read` of [`DxlPlatform`]) allocates nothing on the
//! controller's thread: the per-tick workspace is preallocated (helper brief, conventions).
//! The emulator thread is not counted. Its own test binary, so the counting allocator sees
//! no other test.

// A global allocator is necessarily `unsafe impl`; it only counts and delegates to System.
#![allow(unsafe_code)]

use hexapod_core::{JointTargets, Platform};
use hexapod_dxl::bus::{Bus, BusOptions};
use hexapod_dxl::config::RobotConfig;
use hexapod_dxl::emulator::{Emulator, EmulatorHandle, EmulatorOptions};
use hexapod_dxl::platform::DxlPlatform;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

fn note() {
    let _ = ARMED.try_with(|a| {
        if a.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn a_steady_tick_allocates_nothing() {
    let h = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    // Wide margins: a reply that comes is taken at once, and a late one (a busy machine) must
    // not become a retry, whose error path allocates.
    let port = serialport::new(h.port_name(), 1_000_000)
        .timeout(Duration::from_secs(10))
        .open()
        .unwrap();
    let options = BusOptions {
        margin: Duration::from_secs(10),
        ..BusOptions::default()
    };
    let mut p = DxlPlatform::new(
        Bus::new(port, options),
        RobotConfig::phantomx(h.port_name()),
    );
    let mut targets = JointTargets::default();
    p.write(&targets).unwrap();
    p.read().unwrap();
    ARMED.with(|a| a.set(true));
    for k in 0..5 {
        targets.position[0] = 0.01 * f64::from(k);
        p.write(&targets).unwrap();
        let fb = p.read().unwrap();
        assert!(fb.valid.iter().all(|v| *v));
    }
    ARMED.with(|a| a.set(false));
    assert_eq!(COUNT.with(Cell::get), 0, "allocations during 5 ticks");
}
