//! Integration tests, one test binary (one link) with a module per command: each runs the
//! real `vigil` binary on `problems/` and checks what it prints, writes and exits with;
//! `free_arcs` checks the library's free arcs against brute force.

#![allow(dead_code)]

mod common;

mod decompose;
mod diffdrive;
mod engine;
mod free_arcs;
mod game;
mod obstacles;
mod plot;
mod robust;
mod simulate;
mod synthesize;
