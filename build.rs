//! Link options of the `ptolife` binary alone (the libraries and the tests are untouched): the
//! debug sections it keeps (our crates' line tables and the split-DWARF skeletons) compressed
//! with zlib, which debuggers, `addr2line` and Rust's backtraces read. That takes the binary
//! from 64 MB to 56 MB.

fn main() {
    println!("cargo:rustc-link-arg-bins=-Wl,--compress-debug-sections=zlib");
}
