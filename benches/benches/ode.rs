//! Error against run time of the steady problems, eqs. (66), (70) and (74)-(75): one criterion
//! group per problem, one benchmark per (method, scalar, setting) of the sweep of
//! [`talus_host::report::ode`], timing [`Case::run`](talus_host::report::ode::Case::run). Before
//! each benchmark the case's error against its truth is printed, so that error and time appear
//! side by side. Nothing here asserts a time.
//!
//! `cargo bench -p talus-benches` (all), or with a filter, e.g. `cargo bench -p talus-benches --
//! hump/dopri`.

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use talus_host::report::ode::{Problem, cases};

fn ode(c: &mut Criterion) {
    let all = cases(false);
    for problem in Problem::ALL {
        let mut group = c.benchmark_group(problem.id());
        // Short settings: 118 cases in about 3.5 minutes. The hump's slow runs (up to 0.1 s)
        // use flat sampling, one run per sample; criterion stretches the measurement time of the
        // slowest (RK4 at h = 1e-4 m) to fit its 10 samples, and says so with a warning.
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(1));
        if problem == Problem::Hump {
            group.sampling_mode(SamplingMode::Flat);
        }
        for case in all.iter().filter(|c| c.problem == problem) {
            println!("{}", talus_benches::error_line(case));
            group.bench_function(case.bench_name(), |b| b.iter(|| black_box(case.run())));
        }
        group.finish();
    }
}

criterion_group!(benches, ode);
criterion_main!(benches);
