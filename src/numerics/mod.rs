//! Numerical building blocks that know nothing of fingers: atan2 with exact derivatives
//! ([`angle`]), a complete 1-D root search with
//! exact derivatives ([`roots`]), a 1-D maximum ([`optimize`]) and checked parameter ranges
//! ([`range`]).

pub mod angle;
pub mod optimize;
pub mod range;
pub mod roots;
