//! The short fuzz run of `cargo test`: random call sequences through the real C ABI of each
//! FMU, checked after every call against the model of the FMI 2.0 state machine
//! (`fmu_host::fuzz`). Seeded: the same calls every run. The long run (>= 10^6 calls per
//! FMU) is `cargo run --release -p fmu-host --bin fuzz -- --calls 1000000`.

use fmu_host::fuzz::{self, FuzzConfig, Phase};
use fmu_host::testing;

const CALLS: u64 = 60_000;
const SEEDS: [u64; 3] = [1, 2, 3];

fn fuzz_one(id: &str) {
    let target = testing::fmu(id);
    let foreign = testing::other(&target);
    let mut covered = [[0u64; 6]; 34];
    let (seeds, calls) = if testing::under_valgrind() {
        (&SEEDS[..1], 20_000)
    } else {
        (&SEEDS[..], CALLS)
    };
    for &seed in seeds {
        let config = FuzzConfig {
            seed,
            calls,
            ..FuzzConfig::default()
        };
        let stats = fuzz::run(&target, &foreign, &config, None).unwrap_or_else(|f| panic!("{f}"));
        println!("{id} seed {seed}: {stats}");
        assert_eq!(stats.calls, calls);
        for (f, row) in stats.per_function_phase.iter().enumerate() {
            for (p, n) in row.iter().enumerate() {
                covered[f][p] += n;
            }
        }
        if testing::under_valgrind() {
            // A few thousand calls, for memcheck: the coverage is the native run's.
            continue;
        }
        assert!(
            stats.per_function.iter().all(|&n| n > 0),
            "every function is called"
        );
        assert!(
            stats.deserialize_refused > 0 && stats.deserialized > 0 && stats.states_restored > 0
        );
        if id == "QuadrotorTool" {
            assert!(stats.discards > 0, "the plant escapes now and then");
        }
    }
    if testing::under_valgrind() {
        return;
    }
    // Every function that takes an instance was called in every FMI state.
    for f in fuzz::Function::ALL
        .into_iter()
        .filter(|f| f.takes_component())
    {
        for p in Phase::ALL {
            assert!(
                covered[f as usize][p as usize] > 0,
                "{id}: {} never called in {}",
                f.name(),
                p.name()
            );
        }
    }
    let least = fuzz::Function::ALL
        .into_iter()
        .filter(|f| f.takes_component())
        .flat_map(|f| Phase::ALL.map(|p| covered[f as usize][p as usize]))
        .min()
        .unwrap_or(0);
    println!("{id}: every (function, state) pair called at least {least} times");
}

/// One test per FMU of the registry (`fmu-src/fmus.txt`), so that they run in parallel and
/// fail apart, each named as the FMU in snake case (`quadrotor_tool`).
macro_rules! fuzz_tests {
    ($($id:ident $fixture:ident $snake:ident $model:ty;)*) => {$(
        #[test]
        fn $snake() {
            fuzz_one(stringify!($id));
        }
    )*};
}

fmu_registry::for_each_fmu!(fuzz_tests);
