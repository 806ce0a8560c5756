//! The linear stability of the tracking loop at given points, as CSV on stdout (issue 7): the
//! stability map and its tests compare it with the co-simulations.
//!
//! `cargo run --release -p quadtool-analysis --example linear_stability -- k,b,c,d3 [k,b,c,d3 ...]`
//!
//! Columns: the point; the internal mode's largest real part at hover for the continuous loop
//! (`hover_internal`), all modes but yaw (`hover_abscissa`), the 1 ms sampled loop
//! (`sampled_internal`); along the saddle the Floquet exponents of the continuous loop's
//! periodic orbit (`floquet_internal`, `floquet_abscissa`; empty where no orbit was found, as
//! for `d3 > 0`, whose orbit is too unstable to shoot). All in 1/s; `< 0` is stable.

use quadtool_analysis::{ContinuousLoop, floquet_spectrum, hover_spectrum, sampled_hover_spectrum};
use quadtool_core::closed_loop::{COMMUNICATION_STEP, TrackingLoop};

fn main() {
    println!(
        "k,b,c,d3,hover_internal,hover_abscissa,sampled_internal,floquet_internal,floquet_abscissa"
    );
    for arg in std::env::args().skip(1) {
        let v: Vec<f64> = arg
            .split(',')
            .map(|x| x.trim().parse().expect("k,b,c,d3 are numbers"))
            .collect();
        let [k, b, c, d3] = v[..] else {
            panic!("expected k,b,c,d3, got {arg}");
        };
        let l = TrackingLoop::tracking_scenario(k, b, c, d3);
        let hover = hover_spectrum(&l, c);
        let sampled = sampled_hover_spectrum(&l, c, COMMUNICATION_STEP);
        let floquet = if d3 < 0.0 {
            l.saddle_orbit()
                .ok()
                .map(|orbit| floquet_spectrum(&orbit, &hover))
        } else {
            None
        };
        let (fi, fa) = floquet.map_or((String::new(), String::new()), |f| {
            (
                format!("{:.6}", f.internal_abscissa()),
                format!("{:.6}", f.abscissa()),
            )
        });
        println!(
            "{k},{b},{c},{d3},{:.6},{:.6},{:.6},{fi},{fa}",
            hover.internal_abscissa(),
            hover.abscissa(),
            sampled.internal_abscissa()
        );
    }
}
