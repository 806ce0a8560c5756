fn main() {
    // The FMI logger is variadic (printf-style); stable Rust cannot define such a function,
    // so it is written in C and formats into a non-variadic Rust callback.
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmu_host_logger");
    trivial_fmu();
}

/// The do-nothing C FMU of tests/unload.rs, as a shared object in OUT_DIR; its path is the
/// compile-time variable `TRIVIAL_FMU`. Linux only, like the test that loads it.
fn trivial_fmu() {
    let source = "tests/fixtures/trivial_fmu.c";
    println!("cargo:rerun-if-changed={source}");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() != Ok("linux") {
        return;
    }
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"))
        .join("libTrivialC.so");
    let status = cc::Build::new()
        .opt_level(2)
        .get_compiler()
        .to_command()
        .args([
            "-shared",
            "-fPIC",
            "-fvisibility=hidden",
            "-Wall",
            "-Wextra",
            "-o",
        ])
        .arg(&out)
        .arg(source)
        .status()
        .expect("runs the C compiler");
    assert!(status.success(), "compiling {source} failed");
    println!("cargo:rustc-env=TRIVIAL_FMU={}", out.display());
}
