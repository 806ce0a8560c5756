fn main() {
    // Keep the FMU mapped after dlclose: its panic hook stays registered in the host.
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
