//! The `evolver_node` command-line tool (subcommands land next).
fn main() {}
