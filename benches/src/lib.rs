//! Benchmark helpers: the error line printed next to each timed case.
//!
//! The sweep itself (cases, the timed run, the error against the truth) is defined once, in
//! [`talus_host::report::ode`]; `benches/benches/ode.rs` times [`Case::run`] with criterion, and
//! `talus report ode` times it with `std::time::Instant`.

use talus_host::report::ode::{Case, accuracy};

/// Runs `case` once and describes its error against its truth and its cost, e.g.
/// `hump/rk4/f64/h=0.001: error 9.44e-11 against converged f64 reference, 377028 RHS evaluations`.
pub fn error_line(case: &Case) -> String {
    let name = format!("{}/{}", case.problem.id(), case.bench_name());
    match case.run() {
        Ok(out) => match accuracy(case, &out) {
            Ok(a) => format!(
                "{name}: error {:.2e} against {}, {} RHS evaluations",
                a.error,
                case.problem.truth(),
                out.evaluations
            ),
            Err(e) => format!("{name}: no truth: {e}"),
        },
        Err(e) => format!("{name}: the run failed: {e}"),
    }
}
