//! Everything the analyses produce, written for people and programs: JSON shapes and tables
//! ([`report`]), charts ([`plot`], [`figures`]) and to-scale drawings ([`draw`]).

pub mod draw;
pub mod figures;
pub mod plot;
pub mod report;
