//! A `#![no_std]` static library that calls into `sph-kernel` built with
//! `default-features = false`.
//!
//! It defines its own `#[panic_handler]` and `#[global_allocator]`. If anything in the
//! dependency tree pulled in `std`, the build would fail with a duplicate `panic_impl` lang
//! item, so building this crate proves that the kernel is `no_std` + `alloc`.
//!
//! Build: `cargo build --release --manifest-path nostd-probe/Cargo.toml`.
#![no_std]

extern crate alloc;

use alloc::vec;
use alloc::vec::Vec;
use core::alloc::{GlobalAlloc, Layout};
use core::cell::UnsafeCell;
use core::sync::atomic::{AtomicUsize, Ordering};
use sph_kernel::{
    Acoustic, Config, Domain, Eulerian, Kernel, Morris, SphAle, State, Tait, VanLeer, Vector,
    WendlandC4,
};

/// Size of the bump allocator's arena.
const ARENA: usize = 1 << 20;

#[repr(C, align(16))]
struct Arena([u8; ARENA]);

/// A bump allocator over a static array: allocation moves a cursor, deallocation is a no-op.
struct Bump {
    heap: UnsafeCell<Arena>,
    next: AtomicUsize,
}

// SAFETY: every allocation hands out a disjoint range of the arena, reserved atomically.
unsafe impl Sync for Bump {}

unsafe impl GlobalAlloc for Bump {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let base = self.heap.get() as usize;
        let mut start = 0;
        let reserved = self
            .next
            .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |next| {
                let aligned =
                    (base + next).checked_add(layout.align() - 1)? & !(layout.align() - 1);
                start = aligned - base;
                let end = start.checked_add(layout.size())?;
                (end <= ARENA).then_some(end)
            });
        match reserved {
            Ok(_) => (base + start) as *mut u8,
            Err(_) => core::ptr::null_mut(),
        }
    }

    unsafe fn dealloc(&self, _ptr: *mut u8, _layout: Layout) {}
}

#[global_allocator]
static ALLOCATOR: Bump = Bump {
    heap: UnsafeCell::new(Arena([0; ARENA])),
    next: AtomicUsize::new(0),
};

#[panic_handler]
fn panic(_info: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// Evaluates the Wendland C4 kernel at `r = 0.5`, `h = 1` in 2D (f32).
#[unsafe(no_mangle)]
pub extern "C" fn sph_probe_kernel() -> f32 {
    <WendlandC4 as Kernel>::w::<f32, 2>(0.5, 1.0)
}

/// Runs one `SphAle::rhs` on a 4 x 4 periodic box of particles at rest with a small density
/// perturbation, and returns the largest momentum rate (finite and non-zero when all is well).
#[unsafe(no_mangle)]
pub extern "C" fn sph_probe_rhs() -> f64 {
    let n = 4;
    let dx = 1.0 / n as f64;
    let x: Vec<Vector<f64, 2>> = (0..n * n)
        .map(|k| Vector([((k % n) as f64 + 0.5) * dx, ((k / n) as f64 + 0.5) * dx]))
        .collect();
    let m = x.len();
    let rho: Vec<f64> = (0..m).map(|k| if k == 5 { 1.01 } else { 1.0 }).collect();
    let state = State::from_primitive(x, vec![dx * dx; m], &rho, &vec![Vector::zero(); m]);
    let domain = Domain::periodic(Vector([0.0, 0.0]), Vector([1.0, 1.0]));
    let mut op = SphAle::new(
        WendlandC4,
        Tait::new(1.0, 10.0),
        Acoustic,
        VanLeer,
        Morris,
        Eulerian,
        Config {
            mu: 0.01,
            ..Config::default()
        },
        domain,
        vec![1.5 * dx; m],
    );
    let mut rhs = State::zeros(m);
    op.rhs(0.0, &state, &mut (), &mut rhs);
    rhs.mom.iter().map(|q| q.norm()).fold(0.0, f64::max)
}
