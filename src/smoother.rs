//! The fixed-interval smoother lives beside the filter ([`crate::filter::smoother`]); this path
//! keeps its earlier name.

pub use crate::filter::smoother::*;
