//! The engine's earlier path: everything is in [`crate::engine`].

pub use crate::engine::*;
