use bridgedyn::config;
use bridgedyn::engine::setup;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let n: usize = std::env::args().nth(2).map_or(300, |s| s.parse().unwrap());
    let s = config::load(std::path::Path::new(&path), &[]).unwrap();
    let c = setup::crossing(&s).unwrap();
    for _ in 0..n {
        std::hint::black_box(c.run(None, s.solver.max_error).unwrap());
    }
}
