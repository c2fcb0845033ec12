//! Command-line interface (clap): parse, call the library, print, exit code.
//! Exit codes: 0 success, 1 failure (numerical, I/O, failed validation), 2 bad input.

pub fn main() -> i32 {
    0
}
