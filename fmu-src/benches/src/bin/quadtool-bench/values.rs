//! Sections "values", "cycle" and "overhead": `fmi2GetReal`/`fmi2SetReal` of the exchanged
//! signals, one whole communication step, and the export layer's own overhead, each FMU
//! against its fixture.

use quadtool_bench::stats::time_per_call;

use crate::fmus::{Fmus, Raw, input_values, instance_for, signals, vrs};
use crate::measure::{Rows, calibrate, ratio};
use crate::{Effort, H};

const SECTION: &str = "values";
const CYCLE_SECTION: &str = "cycle";
const OVERHEAD_SECTION: &str = "overhead";

pub fn section(fmus: &Fmus, effort: Effort, rows: &mut Rows) {
    for pair in fmus.pairs() {
        let id = pair.real.id.clone();
        let s = signals(&id);
        let (inputs, outputs) = (vrs(&pair.real, s.inputs), vrs(&pair.real, s.outputs));
        let input_values = input_values(&id, inputs.len());
        let mut out = vec![0.0; outputs.len()];
        let mut cycles = Vec::new();
        for (kind, fmu) in [("", &pair.real), ("no-work fixture ", &pair.fixture)] {
            let instance = instance_for(fmu, &id);
            let raw = Raw::of(&instance);
            let mut bad = 0;
            // A first read brings the outputs up to date; after it, reads are plain copies.
            bad |= raw.get(&outputs, &mut out);
            let n = calibrate(effort.batch_seconds, || bad |= raw.get(&outputs, &mut out));
            let get = time_per_call(effort.runs, n, || bad |= raw.get(&outputs, &mut out));
            let one = [outputs[0]];
            let mut one_value = [0.0];
            let get_one = time_per_call(effort.runs, n, || bad |= raw.get(&one, &mut one_value));
            rows.summary(
                SECTION,
                &format!(
                    "{id}: {kind}fmi2GetReal of {} outputs ({})",
                    outputs.len(),
                    s.outputs.join(", ")
                ),
                "ns",
                get,
            );
            rows.summary(
                SECTION,
                &format!("{id}: {kind}fmi2GetReal of 1 output"),
                "ns",
                get_one,
            );
            if !inputs.is_empty() {
                let set = time_per_call(effort.runs, n, || bad |= raw.set(&inputs, &input_values));
                rows.summary(
                    SECTION,
                    &format!(
                        "{id}: {kind}fmi2SetReal of {} inputs ({})",
                        inputs.len(),
                        s.inputs.join(", ")
                    ),
                    "ns",
                    set,
                );
            }
            // One communication step as a master makes it: set inputs, step, get outputs
            // (the read after the step recomputes what depends on state and inputs).
            let mut t = 0.0;
            let mut one_cycle = || {
                if !inputs.is_empty() {
                    bad |= raw.set(&inputs, &input_values);
                }
                bad |= raw.step(t, H);
                t += H;
                bad |= raw.get(&outputs, &mut out);
            };
            let cycle_n = calibrate(effort.batch_seconds, &mut one_cycle);
            let cycle = time_per_call(effort.runs, cycle_n, &mut one_cycle);
            rows.summary(
                CYCLE_SECTION,
                &format!("{id}: {kind}fmi2SetReal + fmi2DoStep + fmi2GetReal"),
                "ns",
                cycle,
            );
            cycles.push(cycle);
            if !kind.is_empty() {
                // The export layer's own overhead: the fixture's fmi2DoStep + fmi2GetReal of three.
                let three = &outputs[..3];
                let mut three_values = [0.0; 3];
                let mut step_and_get = || {
                    bad |= raw.step(t, H);
                    t += H;
                    bad |= raw.get(three, &mut three_values);
                };
                let n = calibrate(effort.batch_seconds, &mut step_and_get);
                let overhead = time_per_call(effort.runs, n, &mut step_and_get);
                rows.target(
                    OVERHEAD_SECTION,
                    &format!("{}: fmi2DoStep + fmi2GetReal of 3 values", pair.fixture.id),
                    "ns",
                    overhead,
                    "<= 50 ns",
                    overhead.median <= 50.0,
                );
            }
            assert_eq!(bad, 0, "{id}: a call did not return fmi2OK");
        }
        rows.summary(
            CYCLE_SECTION,
            &format!("{id}: ratio to the fixture"),
            "x",
            ratio(cycles[0], cycles[1]),
        );
    }
}
