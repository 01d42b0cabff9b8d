//! Prints a generated chain scene (`ℓ` welded links, `N` subintervals each) as TOML, for
//! scaling studies: `cargo run --release --example chain_scene -- 16 20 > chain16.toml`.

fn main() {
    let arg = |i: usize, d: usize| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    print!("{}", gmsm::mechanism::generate::chain_toml(arg(1, 8), arg(2, 20), 1.0));
}
