//! can-bridge: an FMI 2.0 Co-Simulation FMU on a CAN bus.
//!
//! One module per concern: [`dbc`] reads and checks the frame layout (the DBC file is its one
//! source), [`codec`] packs signals, [`e2e`] is the checksum and counter protection, [`busload`]
//! the worst-case budget, [`bus`] the SocketCAN and in-process backends, [`udp`] python-can's
//! udp_multicast bus, [`mapping`] the signal <-> FMU variable table, [`fmu`] the FMU import
//! (fmi-rs), [`driver`] the motor-driver behaviour of the robot side, [`drive_fault`] the
//! controller's answer to a drive's fault, [`sensor_loss`] its answer to a robot whose sensor
//! frames stop, [`protocol`] the role signals (heartbeat, driver status) by name, [`role`] what
//! each kind of node does with its frames, [`pacing`] lockstep and real time, [`transport`] a
//! node's receive checks and outgoing frames, [`log`] the CSV log, [`stats`] the counts and the
//! run summary, and [`node`] the cycle loop that puts them together. [`canopen`] is
//! `--drives canopen`: the CiA 402 drives (dictionary, EDS, SDO, state machine, PDOs, EMCY,
//! watchdog) and the controller as their master, the transport's CANopen side.

pub mod bus;
pub mod busload;
pub mod canopen;
pub mod codec;
pub mod dbc;
pub mod drive_fault;
pub mod driver;
pub mod e2e;
pub mod fmu;
pub mod launch;
pub mod log;
pub mod mapping;
pub mod node;
pub mod pacing;
pub mod protocol;
pub mod role;
pub mod sensor_loss;
pub mod stats;
pub mod transport;
pub mod udp;
