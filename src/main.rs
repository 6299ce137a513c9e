//! `marsnet`: the command-line front end (see the library, `src/lib.rs`).

fn main() {
    let code = marsnet::main(std::env::args_os());
    if code != 0 {
        std::process::exit(code);
    }
}
