//! Scene configuration exactly as users write it (TOML). These types only mirror the file:
//! validation and derived quantities live in `scene`. Unknown fields are rejected
//! everywhere (`deny_unknown_fields`), and any scalar can be overridden by its dotted path
//! (`overrides`).

pub mod fields;
pub mod load;
pub mod overrides;
pub mod refractive_index;
pub mod seed;
pub mod types;
pub mod validation;

pub use load::{load_config, load_config_text, LoadedConfig};
pub use refractive_index::{CauchyIndex, RefractiveIndexConfig, SellmeierIndex};
pub use types::*;
pub use validation::{ExpectConfig, Tolerance, ValidationConfig};
