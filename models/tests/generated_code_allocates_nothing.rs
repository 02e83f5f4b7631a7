//! The generated hot-loop methods of every registered model allocate nothing
//! (docs/design.md, "Hot loops allocate nothing"): a counting allocator sees zero
//! allocations on this thread while they run.

use costate_runtime::lanes::F64x4;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn rhs_jacobian_functions_of_every_model_allocate_nothing() {
    // The counter sees an allocation when there is one.
    let probe = allocations();
    let v = std::hint::black_box(vec![1u8; 16]);
    assert_eq!(allocations(), probe + 1);
    drop(v);

    let models = costate_models::registry::models();
    assert!(models.len() >= 2);
    for m in models {
        let (n, np) = (m.dim(), m.n_params());
        let y: Vec<f64> = (0..n).map(|i| 0.7 + 0.05 * i as f64).collect();
        let p: Vec<f64> = (0..np).map(|i| 0.9 + 0.03 * i as f64).collect();
        let mut dy = vec![0.0; n];
        let mut jac = vec![0.0; n * n];
        let mut pjac = vec![0.0; n * np];
        let mut u = vec![0.0; m.n_controls()];
        let mut grad = vec![0.0; n];
        let mut pgrad = vec![0.0; np];
        let s: Vec<f64> = (0..n * 4).map(|i| 0.1 * i as f64 - 1.0).collect();
        let mut ds = vec![0.0; n * 4];
        let mut values = vec![0.0; m.jacobian_nnz()];
        let y4: Vec<F64x4> = y.iter().map(|&v| F64x4::splat(v)).collect();
        let mut dy4 = vec![F64x4::default(); n];
        let mut values4 = vec![F64x4::default(); m.jacobian_nnz()];
        let before = allocations();
        m.rhs(0.3, &y, &p, &mut dy);
        m.jacobian(0.3, &y, &p, &mut jac);
        m.rhs_and_jacobian(0.3, &y, &p, &mut dy, &mut jac);
        m.param_jacobian(0.3, &y, &p, &mut pjac);
        m.jacobian_times(0.3, &y, &p, &s, 4, &mut dy, &mut ds, &mut jac);
        m.rhs_and_jacobian_sparse(0.3, &y, &p, &mut dy, &mut values);
        m.rhs_and_jacobian_sparse_x4(0.3, &y4, &p, &mut dy4, &mut values4);
        let h = m.hamiltonian(0.3, &y, &p);
        m.control_values(0.3, &y, &p, &mut u);
        let mut sum = h;
        for k in 0..m.functions().len() {
            sum += m.function(k, 0.3, &y, &p);
            sum += m.function_gradient(k, 0.3, &y, &p, &mut grad);
            assert!(m.function_param_gradient(k, 0.3, &y, &p, &mut pgrad));
            sum += pgrad.iter().sum::<f64>();
        }
        let after = allocations();
        assert_eq!(after - before, 0, "model `{}` allocated", m.name());
        // The calls did something (and cannot be optimized away).
        assert!(
            dy.iter()
                .chain(&jac)
                .chain(&ds)
                .chain(&values)
                .any(|v| *v != 0.0)
                && values4.iter().any(|v| v.0 != [0.0; 4]),
            "model `{}`",
            m.name()
        );
        std::hint::black_box(sum);
    }
}
