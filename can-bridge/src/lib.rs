//! can-bridge: an FMI 2.0 Co-Simulation FMU on a CAN bus.
//!
//! One module per concern: [`dbc`] reads and checks the frame layout (the DBC file is its one
//! source), [`codec`] packs signals, [`e2e`] is the checksum and counter protection, [`busload`]
//! the worst-case budget, [`bus`] the SocketCAN and in-process backends, [`udp`] python-can's udp_multicast bus, [`mapping`] the
//! signal <-> FMU variable table, [`fmu`] the FMU import (fmi-rs), [`driver`] the motor-driver
//! behaviour of the robot side, and [`node`] the cycle loop (lockstep and real time).

pub mod bus;
pub mod busload;
pub mod codec;
pub mod dbc;
pub mod driver;
pub mod e2e;
pub mod fmu;
pub mod launch;
pub mod mapping;
pub mod node;
pub mod udp;
