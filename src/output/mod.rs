//! Everything the analyses produce, written for people and programs: JSON shapes and tables
//! ([`report`], [`reports`]), charts ([`plot`], [`figures`]) and to-scale drawings ([`draw`]),
//! written to standard output or atomically to files ([`write`](mod@write)).

pub mod draw;
pub mod export;
pub mod figures;
pub mod plot;
pub mod report;
pub mod reports;
pub mod write;
