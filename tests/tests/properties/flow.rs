//! Flow: SteadyFlow (57), (74), (75).

use crate::checks::{Known, alpha_invalid, judge, k_invalid, rel};
use crate::strategies::{alpha_param, any_f64, g_param, k_param, q_param};
use crate::{R, config};
use proptest::prelude::*;
use talus_kernel::bed::{Bed, GaussianHump};
use talus_kernel::flow::SteadyFlow;
use talus_kernel::{Real, limits};

/// SteadyFlow::new validates q in (0, 1e4], g in (0, 1e3], K in (0, 1e6], α in (0, 1e3]. For a
/// valid flow:
/// * the critical depth is finite, positive and equals (q²/(K g))^(1/3), computed here from
///   logarithms (independent of the kernel's root), to 1e-12 (f64) or 1e-5 (f32) relative;
/// * `hxx` is `None` exactly where h ≤ 0 or h is NaN (its documentation);
/// * `hxx` inverts `momentum` for moderate states (the definition of eq. 74 solved for h_xx).
#[allow(clippy::too_many_arguments)] // one generated case: the flow, the state and the bed drawn by proptest
fn flow_case<T: Real>(
    q: f64,
    g: f64,
    k: f64,
    alpha: f64,
    state: [f64; 3],
    moderate: [f64; 4],
    bed_x: f64,
) -> R {
    let (qt, gt, kt, at) = (
        T::from_f64(q),
        T::from_f64(g),
        T::from_f64(k),
        T::from_f64(alpha),
    );
    let r = SteadyFlow::new(qt, gt, kt, at);
    let mut known = Known::default();
    known.bad_if(!limits::Q.contains(qt), "q");
    known.bad_if(!limits::G.contains(gt), "g");
    known.bad_if(k_invalid(kt), "k");
    known.bad_if(alpha_invalid(at), "alpha");
    judge(&r, &known)?;
    let Ok(flow) = r else {
        return Ok(());
    };
    let eps = T::EPSILON.to_f64();
    let hc = flow.critical_depth().to_f64();
    let (qv, gv, kv) = (qt.to_f64(), gt.to_f64(), kt.to_f64());
    let truth = ((2.0 * qv.ln() - kv.ln() - gv.ln()) / 3.0).exp();
    prop_assert!(
        hc.is_finite() && hc > 0.0,
        "critical depth {hc} for q {qv:e}, g {gv:e}, K {kv:e} (truth {truth:e})"
    );
    let tol = if T::NAME == "f64" { 1e-12 } else { 1e-5 };
    prop_assert!(
        rel(hc, truth) <= tol,
        "critical depth {hc:e} for q {qv:e}, g {gv:e}, K {kv:e}; truth {truth:e}"
    );

    let bed = GaussianHump::<T>::sivakumaran().at(T::from_f64(bed_x));
    let [h, hx, hxx] = state.map(T::from_f64);
    let inv = flow.hxx(T::from_f64(1.0), h, hx, &bed);
    prop_assert_eq!(
        inv.is_none(),
        !(h > T::ZERO),
        "hxx(h = {:?}) = {:?}",
        h,
        inv
    );
    // Nothing here may panic, whatever the state.
    let _ = (
        flow.momentum(h, hx, hxx, &bed),
        flow.bed_pressure_head(h, hx, hxx, &bed),
        flow.hydrostatic_momentum(h),
        flow.specific_energy(h),
    );

    // Round trip on a moderate state of a moderate flow: M is computed in T and inverted in T;
    // the inversion subtracts the hydrostatic part (relative size g h³/q² ≤ 1e5 here) from M, so
    // the recovered h_xx is good to about 1e5 ε relative to the scale of the terms.
    let [h, hx, hxx, x] = moderate.map(T::from_f64);
    let moderate_flow = (0.01..=1.0).contains(&qv)
        && (0.1..=10.0).contains(&kv)
        && (1.0..=10.0).contains(&at.to_f64())
        && (1.0..=20.0).contains(&gv);
    if moderate_flow {
        let bed = GaussianHump::<T>::sivakumaran().at(x);
        let m = flow.momentum(h, hx, hxx, &bed);
        let back = flow.hxx(m, h, hx, &bed);
        prop_assert!(back.is_some());
        let back = back.map_or(f64::NAN, |v| v.to_f64());
        let scale = 1.0 + hxx.to_f64().abs() + hx.to_f64().powi(2) / h.to_f64() + 10.0;
        let allowed = 1e5 * gv * h.to_f64().powi(3) / qv.powi(2) * eps * scale + 1e3 * eps * scale;
        prop_assert!(
            (back - hxx.to_f64()).abs() <= allowed,
            "hxx round trip: {back} vs {hxx:?} (allowed {allowed:e})"
        );
    }
    Ok(())
}

fn moderate_state() -> BoxedStrategy<[f64; 4]> {
    (0.02..1.0f64, -1.0..1.0f64, -10.0..10.0f64, -1.0..1.0f64)
        .prop_map(|(h, hx, hxx, x)| [h, hx, hxx, x])
        .boxed()
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn steady_flow_f64(
        q in q_param(), g in g_param(), k in k_param(), alpha in alpha_param(),
        state in (any_f64(), any_f64(), any_f64()).prop_map(|(a, b, c)| [a, b, c]),
        moderate in moderate_state(),
        bed_x in any_f64(),
    ) {
        flow_case::<f64>(q, g, k, alpha, state, moderate, bed_x)?;
    }

    #[test]
    fn steady_flow_f32(
        q in q_param(), g in g_param(), k in k_param(), alpha in alpha_param(),
        state in (any_f64(), any_f64(), any_f64()).prop_map(|(a, b, c)| [a, b, c]),
        moderate in moderate_state(),
        bed_x in any_f64(),
    ) {
        flow_case::<f32>(q, g, k, alpha, state, moderate, bed_x)?;
    }
}
