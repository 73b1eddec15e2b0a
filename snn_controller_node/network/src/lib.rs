//! Spiking neural network controller of the memristive-SNN reproduction
//! (MODEL.md §1–§4): the genome and its JSON format, the network's processing
//! steps with memristive plasticity, the mapping from output spikes to an action, and the
//! controller that steps both (`controller::Controller::step`, the one every path calls).
//!
//! This library is a pure core: no DDS, no async runtime, no clock, no files. It is a crate
//! of its own (a library and nothing else) so that purity is a crate boundary: the
//! `snn_controller` node is the `snn_controller_node` crate over it.

pub mod action;
pub mod controller;
pub mod genome;
pub mod messages;
pub mod network;
pub mod reading;
pub mod simulate;
