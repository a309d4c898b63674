//! Linearized equations of motion about a configuration (modes).
