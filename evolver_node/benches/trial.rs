//! Trial benchmarks (land with the runner).
fn main() {}
