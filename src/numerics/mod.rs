//! Numerical building blocks that know nothing of fingers: a complete 1-D root search with
//! exact derivatives ([`roots`]), a 1-D maximum ([`optimize`]) and checked parameter ranges
//! ([`range`]).

pub mod optimize;
pub mod range;
pub mod roots;
