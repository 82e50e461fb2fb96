//! sqrt, exp and cos of the kernel's scalar backends: f32 through libm, f32 with micromath's
//! functions (`Mf32`), and fixed point I32F32 (`Fx32`, the kernel's) and I16F16 (`Fx16`), each
//! over 256 inputs from the range the kernel feeds the function (as `talus report scalar`
//! measures their error), plus a multiply-add-divide chain for the four operations.
//!
//! `cargo bench -p talus-benches --bench scalar`. Times are per batch of 256 calls on the host;
//! on a 32-bit core without FPU the ratios differ (I32F32 multiplies 64 × 64 → 128 bits).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use talus_kernel::Real;
use talus_kernel::scalar::{Fx16, Fx32, Mf32};

const N: usize = 256;

fn inputs(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    (0..N)
        .map(|i| {
            let t = i as f64 / (N - 1) as f64;
            if log {
                10f64.powf(lo + (hi - lo) * t)
            } else {
                lo + (hi - lo) * t
            }
        })
        .collect()
}

fn bench_type<T: Real>(c: &mut Criterion, name: &str) {
    let conv = |v: Vec<f64>| -> Vec<T> { v.into_iter().map(T::from_f64).collect() };
    let sqrt_x = conv(inputs(-6.0, 6.0, true));
    let exp_x = conv(inputs(-30.0, 0.0, false));
    let cos_x = conv(inputs(0.0, std::f64::consts::FRAC_PI_2, false));
    let arith_x = conv(inputs(0.1, 10.0, false));
    let mut g = c.benchmark_group(name);
    g.bench_function("sqrt", |b| {
        b.iter(|| {
            let mut acc = T::ZERO;
            for &x in &sqrt_x {
                acc += black_box(x).sqrt();
            }
            acc
        })
    });
    g.bench_function("exp", |b| {
        b.iter(|| {
            let mut acc = T::ZERO;
            for &x in &exp_x {
                acc += black_box(x).exp();
            }
            acc
        })
    });
    g.bench_function("cos", |b| {
        b.iter(|| {
            let mut acc = T::ZERO;
            for &x in &cos_x {
                acc += black_box(x).cos();
            }
            acc
        })
    });
    // x·y + x/y: one of each operation the right-hand sides use most.
    g.bench_function("mul-add-div", |b| {
        b.iter(|| {
            let mut acc = T::ZERO;
            for w in arith_x.windows(2) {
                let (x, y) = (black_box(w[0]), black_box(w[1]));
                acc += x * y + x / y;
            }
            acc
        })
    });
    g.finish();
}

fn scalars(c: &mut Criterion) {
    bench_type::<f32>(c, "f32-libm");
    bench_type::<Mf32>(c, "f32-micromath");
    bench_type::<Fx32>(c, "i32f32");
    bench_type::<Fx16>(c, "i16f16");
}

criterion_group!(benches, scalars);
criterion_main!(benches);
