//! The plain gateway: signals only.

use super::{Inputs, Role};
use crate::protocol::RoleKind;
use crate::transport::RxSet;

pub struct Gateway;

impl Role for Gateway {
    fn kind(&self) -> RoleKind {
        RoleKind::Plain
    }

    fn apply(&mut self, _k: u64, rx: &RxSet, inputs: &mut Inputs) {
        inputs.feed(rx);
    }
}
