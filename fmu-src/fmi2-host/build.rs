fn main() {
    // The FMI logger is variadic (printf-style); stable Rust cannot define such a function,
    // so it is written in C and formats into a non-variadic Rust callback.
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("fmi2_host_logger");
}
