// Diagnostic only: the project's own JO X^A, Y^A (Lubrication::with_params(n, ..).exact_series)
// for comparison with libstokes. `jo_check N` prints coefficients and sample scalars;
// `jo_check N -` reads distances s (one per line) from stdin and prints "x11 x12 y11 y12" per line.
use std::io::BufRead;
use stokesbed::hydro::lubrication::Lubrication;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(147);
    let lub = Lubrication::with_params(n, 16);
    if args.get(2).map(|s| s == "-").unwrap_or(false) {
        for line in std::io::stdin().lock().lines() {
            let s: f64 = line.unwrap().trim().parse().unwrap();
            let p = lub.exact_series(s);
            println!("{:?} {:?} {:?} {:?}", p.x11, p.x12, p.y11, p.y12);
        }
        return;
    }
    let xa = lub.xa_coefficients();
    let ya = lub.ya_coefficients();
    println!("{{\"n\": {n}, \"xa\": {:?}, \"ya\": {:?}, \"scalars\": [", xa, ya);
    let ss = [2.0 + 1e-8, 2.000001910237935, 2.0001, 2.001, 2.01, 2.1, 2.5, 3.0, 3.9];
    for (k, s) in ss.iter().enumerate() {
        let p = lub.exact_series(*s);
        println!("[{s:?}, {:?}, {:?}, {:?}, {:?}]{}", p.x11, p.x12, p.y11, p.y12, if k + 1 < ss.len() { "," } else { "" });
    }
    println!("]}}");
}
