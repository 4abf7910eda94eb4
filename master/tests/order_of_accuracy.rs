//! Measured order of accuracy of the coupling schemes on a linear oscillator split across three
//! units (rail mass in C, pad, lumped support), against its exact solution.

mod common;

use master::run::RunOptions;

fn errors(coupling: &str, name: &str) -> Vec<f64> {
    [2e-4, 1e-4, 5e-5, 2.5e-5]
        .iter()
        .map(|&h| {
            let text = common::oscillator_scene(h, 0.01, coupling, "");
            let (headers, rows, _, _) =
                common::run_text(&text, &format!("{name}-{h:e}"), RunOptions::default()).unwrap();
            common::max_error(&headers, &rows)
        })
        .collect()
}

fn orders(e: &[f64]) -> Vec<f64> {
    e.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

const TIGHT: &str = r#"
[[coupling.tolerance]]
variable = "*"
absolute = 1e-3

"#;

#[test]
fn explicit_jacobi_is_first_order() {
    let e = errors("scheme = \"jacobi\"\niterative = false", "explicit-jacobi");
    let p = orders(&e);
    eprintln!("explicit Jacobi errors {e:?} orders {p:?}");
    assert!(p.iter().all(|&p| (0.8..1.25).contains(&p)), "orders {p:?}");
}

#[test]
fn iterative_jacobi_with_first_order_hold_is_second_order() {
    let c = format!("scheme = \"jacobi\"\niterative = true\nhold = \"first\"\nmax_iterations = 100\nacceleration = {{ method = \"iqn-ils\" }}\n{TIGHT}");
    let e = errors(&c, "iterative-foh");
    let p = orders(&e);
    eprintln!("iterative Jacobi FOH errors {e:?} orders {p:?}");
    assert!(p.iter().all(|&p| (1.8..2.3).contains(&p)), "orders {p:?}");
}

#[test]
fn iterative_jacobi_with_zero_order_hold_is_first_order() {
    let c = format!("scheme = \"jacobi\"\niterative = true\nhold = \"zero\"\nmax_iterations = 100\nacceleration = {{ method = \"iqn-ils\" }}\n{TIGHT}");
    let e = errors(&c, "iterative-zoh");
    let p = orders(&e);
    eprintln!("iterative Jacobi ZOH errors {e:?} orders {p:?}");
    assert!(p.iter().all(|&p| (0.8..1.25).contains(&p)), "orders {p:?}");
}
