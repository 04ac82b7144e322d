//! The motor drivers as CANopen CiA 402 drives (issue 14 §3), beside the DBC protocol:
//! `--drives canopen`.
//!
//! - [`od`]: the object dictionary of one drive, written once, and its EDS (CiA 306);
//! - [`sdo`]: the SDO server of a drive and the client requests of the master;
//! - [`pdo`]: what each PDO carries (its mapping in the dictionary) and the rules for a master
//!   that maps other objects (CiA 301's dynamic mapping);
//! - [`cia402`]: the drive state machine (controlword, statusword);
//! - [`drive`]: one drive node (NMT, heartbeat, SYNC-driven PDOs, EMCY, watchdog);
//! - [`port`]: the CANopen side of a bridge node: the robot's 18 drives, or the controller as
//!   their master (NMT, SDO start-up, SYNC producer, PDO exchange).
//!
//! Units of the drive objects (CiA 402 leaves them to the device; ours, documented in the EDS):
//! - torque objects (0x6071 target torque, 0x6072 max torque, 0x6077 torque actual) in per mille
//!   of the rated torque 0x6076, which is K_t times the 10 A driver limit: 1 ‰ = 10 mA of motor
//!   current;
//! - 0x6078 current actual in per mille of the rated current 0x6075 (10 000 mA);
//! - 0x6064 position actual in 1e-5 rad, 0x606C velocity actual in 1e-5 rad/s.
//!
//! The PDOs carry no checksum or counter: CANopen protects a frame by CAN's own CRC and places it
//! in time by the SYNC (with its counter, 0x1019). What that leaves open, against the DBC
//! protocol's E2E, is in docs/decisions.md ("CAN bridge").

pub mod cia402;
pub mod drive;
pub mod od;
pub mod pdo;
pub mod port;
pub mod sdo;

pub use drive::{CoFrame, DriveNode, DriveReport, NmtState};
pub use od::{SHIPPED_EDS, dictionary, eds};
pub use sdo::SdoServer;
