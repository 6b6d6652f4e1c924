//! Everything the analyses produce, written for people and programs: JSON shapes and tables
//! ([`report`], [`reports`]), charts ([`plot`], [`figures`]), to-scale drawings ([`draw`]) and
//! workshop files ([`export`]: DXF and SVG at 1:1),
//! written to standard output or atomically to files ([`write`](mod@write)).

pub mod draw;
pub mod export;
pub mod figures;
pub mod general_sensitivity;
pub mod plot;
pub mod report;
pub mod reports;
pub mod write;
