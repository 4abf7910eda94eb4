//! Compiles the C logger shim: FMI's logger is variadic, and stable Rust cannot define a variadic
//! function, so a few lines of C format the message with `vsnprintf` and forward it to Rust.
fn main() {
    println!("cargo:rerun-if-changed=csrc/logger.c");
    cc::Build::new()
        .file("csrc/logger.c")
        .compile("master_logger");
}
