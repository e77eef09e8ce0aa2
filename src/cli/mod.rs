//! CLI subcommands that need more than a few lines.
pub mod bench;
pub mod classify;
pub mod map;
pub mod plots;
pub mod prepare;
pub mod run;
pub mod study;
pub mod sweep;
