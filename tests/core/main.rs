//! Core tests: reference numbers, analytic limits and invariants. They run natively and, on
//! wasm32, in a dedicated browser worker, as the core does in the product.
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_dedicated_worker);

#[cfg(all(not(target_arch = "wasm32"), feature = "cli"))]
mod cli_faults;
mod cohesion;
mod deflation;
mod dense;
mod dynamics;
mod ewald;
mod fluidization;
mod implicit;
mod iterative;
mod lubrication;
mod names;
mod neighbors;
mod parameters;
mod point_run;
mod prepared;
mod pressure_drop;
mod regime;
mod reproducibility;
mod resistance;
mod rng;
mod rotation;
mod scenes;
mod spectral;
mod stability;
mod stats;
mod steppers;
#[cfg(not(target_arch = "wasm32"))]
mod sweep;
mod voids;
