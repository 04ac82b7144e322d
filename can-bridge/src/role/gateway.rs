//! The plain gateway: signals only.

use super::{Inputs, Role};
use crate::transport::RxSet;

pub struct Gateway;

impl Role for Gateway {
    fn apply(&mut self, _k: u64, rx: &RxSet, inputs: &mut Inputs) {
        inputs.feed(rx);
    }
}
