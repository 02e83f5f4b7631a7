//! The integration hot loop allocates nothing: a counting global allocator
//! (counting only on the test's own thread) sees zero allocations in repeated
//! propagations once the workspaces exist.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::kepler::{periapsis_state, Kepler};
use costate_runtime::integrate::{Dop853, Event, Options};
use costate_runtime::variational::Propagator;

struct Counting;

thread_local! {
    static COUNT: Cell<Option<usize>> = const { Cell::new(None) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = COUNT.try_with(|c| {
            if let Some(n) = c.get() {
                c.set(Some(n + 1));
            }
        });
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = COUNT.try_with(|c| {
            if let Some(n) = c.get() {
                c.set(Some(n + 1));
            }
        });
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(Some(0)));
    f();
    COUNT.with(|c| c.replace(None)).unwrap()
}

#[test]
fn counter_sees_allocations() {
    // The instrument works: a Vec allocates.
    let n = allocations(|| {
        let v: Vec<f64> = Vec::with_capacity(std::hint::black_box(10));
        std::hint::black_box(&v);
    });
    assert_eq!(n, 1);
}

#[test]
fn propagations_allocate_nothing_after_warm_up() {
    let p = [1.0, 0.0, 0.0, 0.0];
    let y0 = periapsis_state(1.0, 1.0, 0.3, 0.4, [0.3, -0.2, 0.1, 0.5, 0.4, -0.6]);
    let mut prop = Propagator::new(&Kepler, &p, Options::new(1e-12, 1e-12)).unwrap();
    let mut y = y0;
    let mut phi = vec![0.0; 144];
    prop.propagate_stm(0.0, 5.0, &mut y, &mut phi, &mut [])
        .unwrap();

    // Events are boxed once, when created; using them allocates nothing.
    let mut events = [Event::new(|_t, z: &[f64]| z[0] - 0.5).terminal(false)];
    prop.propagate_stm(0.0, 5.0, &mut y, &mut phi, &mut events)
        .unwrap();

    let mut steps = 0;
    let n = allocations(|| {
        for _ in 0..3 {
            y = y0;
            prop.propagate_stm(0.0, 5.0, &mut y, &mut phi, &mut events)
                .unwrap();
            y = y0;
            let out = prop
                .propagate_stm(0.0, 5.0, &mut y, &mut phi, &mut [])
                .unwrap();
            steps += out.stats.accepted;
            y = y0;
            prop.propagate(0.0, 5.0, &mut y, &mut [], &mut ()).unwrap();
        }
    });
    assert!(steps > 30);
    assert_eq!(n, 0, "{n} allocations in {steps} steps");
}

#[test]
fn plain_integration_allocates_nothing_after_warm_up() {
    let mut sys = |_t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    };
    let mut integ = Dop853::new(Options::new(1e-12, 1e-12));
    let mut y = [1.0, 0.0];
    integ.integrate_to(&mut sys, 0.0, 1.0, &mut y).unwrap();
    let n = allocations(|| {
        let mut y = [1.0, 0.0];
        integ.integrate_to(&mut sys, 0.0, 50.0, &mut y).unwrap();
    });
    assert_eq!(n, 0);
}

#[test]
fn vern9_one_wide_and_four_wide_allocate_nothing_after_warm_up() {
    use costate_runtime::integrate::{Method, Vern9x4};
    use costate_runtime::lanes::F64x4;
    use costate_runtime::Model;
    let p = [1.0, 0.0, 0.0, 0.0];
    let y0 = periapsis_state(1.0, 1.0, 0.3, 0.4, [0.3, -0.2, 0.1, 0.5, 0.4, -0.6]);
    let options = Options::new(1e-12, 1e-12).with_method(Method::Vern9);
    let mut prop = Propagator::new(&Kepler, &p, options.clone()).unwrap();
    let mut y = y0;
    prop.propagate(0.0, 5.0, &mut y, &mut [], &mut ()).unwrap();
    let mut phi = vec![0.0; 144];
    prop.propagate_stm(0.0, 5.0, &mut y, &mut phi, &mut [])
        .unwrap();
    let mut lanes = Vern9x4::new(options);
    let start: Vec<F64x4> = y0.iter().map(|&v| F64x4::splat(v)).collect();
    let mut y4 = start.clone();
    let mut sys = |t: F64x4, y: &[F64x4], dy: &mut [F64x4]| Kepler.rhs_x4(t, y, &p, dy);
    let warm = lanes.integrate(&mut sys, 0.0, 5.0, &mut y4, 4);
    assert!(warm.iter().all(|r| r.is_ok()), "{warm:?}");
    let mut steps = 0;
    let n = allocations(|| {
        for _ in 0..3 {
            y = y0;
            steps += prop
                .propagate(0.0, 5.0, &mut y, &mut [], &mut ())
                .unwrap()
                .stats
                .accepted;
            y = y0;
            prop.propagate_stm(0.0, 5.0, &mut y, &mut phi, &mut [])
                .unwrap();
            y4.copy_from_slice(&start);
            let r = lanes.integrate(&mut sys, 0.0, 5.0, &mut y4, 4);
            steps += r[0].as_ref().unwrap().stats.accepted;
        }
    });
    assert!(steps > 30, "the propagations did work ({steps} steps)");
    assert_eq!(n, 0, "{n} allocations in Vern9 propagations");
}
