fn main() {
    // As the real FMUs: keep the binary mapped after dlclose (its panic hook stays registered).
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
