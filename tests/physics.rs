//! Physics checks of the DEM core against closed-form answers.

use rpfc::script::{Options, Session};

fn session() -> Session {
    Session::new(Options {
        quiet: true,
        ..Default::default()
    })
}

fn run(s: &Session, src: &str) {
    if let Err(e) = s.run_source(src, "physics", false) {
        panic!("script failed: {e}\n--- source ---\n{src}");
    }
}

fn hist(s: &Session, name: &str) -> Vec<f64> {
    let w = s.world();
    let i = w.histories.find(name).expect("history");
    w.histories.list[i].values.clone()
}

struct Collision {
    e: f64,
    tc: f64,
}

fn collide(beta: f64, dt: Option<f64>) -> Collision {
    let s = session();
    let r = 0.5e-3;
    let ts = match dt {
        Some(dt) => format!("model mechanical timestep fix {dt:e}"),
        None => "model mechanical timestep automatic".to_string(),
    };
    run(
        &s,
        &format!(
            "model new
model domain extent -0.01 0.01
{ts}
contact cmat default model linear property kn 1e6 ks 0 dp_nratio {beta} dp_mode 0
ball create id 1 radius {r:e} position ({x1:e},0)
ball create id 2 radius {r:e} position ({x2:e},0)
ball attribute density 2650
ball attribute velocity-x 0.5 range id 1
ball attribute velocity-x -0.5 range id 2
history interval 1
ball history name 'x1' position-x id 1
ball history name 'x2' position-x id 2
model cycle {n}",
            n = match dt { Some(dt) => (3e-4 / dt) as u64, None => 5000 },
            x1 = -(r + 2e-6),
            x2 = r + 2e-6
        ),
    );
    let x1 = hist(&s, "x1");
    let x2 = hist(&s, "x2");
    let w = s.world();
    let vrel = w.balls.vel[1].x - w.balls.vel[0].x;
    let t: Vec<f64> = {
        let i = w.histories.find("x1").unwrap();
        w.histories.list[i].times.clone()
    };
    let gap: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| b - a - 2.0 * r).collect();
    let mut t0 = None;
    let mut t1 = None;
    for k in 1..gap.len() {
        let cross = |k: usize| t[k - 1] + (t[k] - t[k - 1]) * gap[k - 1] / (gap[k - 1] - gap[k]);
        if t0.is_none() && gap[k - 1] > 0.0 && gap[k] <= 0.0 {
            t0 = Some(cross(k));
        } else if t0.is_some() && gap[k - 1] <= 0.0 && gap[k] > 0.0 {
            t1 = Some(cross(k));
            break;
        }
    }
    Collision {
        e: vrel / 1.0,
        tc: t1.unwrap() - t0.unwrap(),
    }
}

#[test]
fn explore_collision() {
    let m = 2650.0 * std::f64::consts::PI * 0.25e-6;
    let ms = m / 2.0;
    let w0 = (1e6 / ms).sqrt();
    for beta in [0.0, 0.1, 0.3] {
        for f in [0.01, 0.005, 0.002] {
            let dt = f * (ms / 1e6f64).sqrt();
            let c = collide(beta, Some(dt));
            let e = (-std::f64::consts::PI * beta / (1.0f64 - beta * beta).sqrt()).exp();
            let tc = std::f64::consts::PI / (w0 * (1.0f64 - beta * beta).sqrt());
            println!("beta {beta} f {f}: e {} exact {e} rel {:e}; tc {} exact {tc} rel {:e}", c.e, c.e / e - 1.0, c.tc, c.tc / tc - 1.0);
        }
    }
}
