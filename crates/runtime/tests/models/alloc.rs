//! The hot path does not allocate: a counting global allocator (per thread, so parallel tests do not
//! disturb each other) watches a warmed-up workspace through every hot-path call.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use kane_runtime::{
    accelerations, dependent_speeds, projected_state_derivative, solve_configuration, state_derivative,
    Workspace,
};

use crate::pendulum::Pendulum;
use crate::sleigh::Sleigh;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Allocations made on this thread by `f`.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn hot_path_does_not_allocate() {
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1, "the counter counts");
    let p = [1.7, 9.81, 0.8];
    let mut ws = Workspace::new(&Pendulum);
    let mut x = [0.3, -0.5, 0.4, 0.0];
    let mut dx = [0.0; 4];
    let count = allocations(|| {
        let (q, u) = x.split_at_mut(2);
        solve_configuration(&Pendulum, q, &p, &mut ws).unwrap();
        dependent_speeds(&Pendulum, q, u, &p, &mut ws).unwrap();
        accelerations(&Pendulum, q, u, &[0.1], &p, &mut ws).unwrap();
        state_derivative(&Pendulum, &x, &[0.1], &p, &mut ws, &mut dx).unwrap();
        projected_state_derivative(&Pendulum, &[0.31, -0.5, 0.41, 0.0], &[0.1], &p, &mut ws, &mut dx)
            .unwrap();
    });
    assert_eq!(count, 0);

    let p = [2.3, 0.4, 0.35];
    let mut ws = Workspace::new(&Sleigh);
    let mut x = [0.0, 0.0, 0.3, 1.0, 0.2, 0.0];
    let mut dx = [0.0; 6];
    let count = allocations(|| {
        let (q, u) = x.split_at_mut(3);
        dependent_speeds(&Sleigh, q, u, &p, &mut ws).unwrap();
        state_derivative(&Sleigh, &x, &[0.2, 0.1], &p, &mut ws, &mut dx).unwrap();
    });
    assert_eq!(count, 0);
}
