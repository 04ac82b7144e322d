//! Shared test helpers: the toy model.
#![allow(dead_code)]

use fmi2_export::*;

include!("toy.rs");
