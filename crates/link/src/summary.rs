//! summary placeholder
