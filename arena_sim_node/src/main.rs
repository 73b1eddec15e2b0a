//! The `arena_sim_node` binary, the whole of this crate (the arena is `snn_arena`): the
//! `arena_sim` ROS 2 node (see `node`). Parsing and the node
//! live in `cli` and `node`; this file only hands over and returns the exit code.

mod cli;
mod node;

fn main() -> std::process::ExitCode {
    node::app::main()
}
