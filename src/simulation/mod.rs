//! Simulation (wip).
