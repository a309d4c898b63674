//! Every integration test of this package in one test binary: one link against the
//! heavy dependencies instead of one per file. Each module is one former test file;
//! `cargo test --release --test suite <module>::` runs one of them.

mod common;
mod arm26_paths;
mod arm_shoulder_model;
mod budget;
mod contact;
mod custom_joints;
mod convergence;
mod driving;
mod energy;
mod evaluation_cache;
mod feedback;
mod figures;
mod flexible_fields;
mod forearm_claims;
mod hostile_input;
mod joint_limits;
mod linearized_modes;
mod muscle_paths;
mod opensim_import;
mod opensim_muscle_forward;
mod paper_equations;
mod path_features;
mod path_points_opensim;
mod quasi_static;
mod rapier_oracle;
mod reactions;
mod shape_integrals;
mod stiff_jacobian;
mod stiffening;
mod section_loads;
mod surface_stress;
