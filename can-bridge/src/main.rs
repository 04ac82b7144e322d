//! can-bridge: not implemented yet (issue 4). This binary only tells the user so.
fn main() {
    eprintln!("can-bridge: the CAN bridge is not implemented yet (see issue 4)");
    std::process::exit(2);
}
