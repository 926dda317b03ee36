//! Seeded scene generators (`planfig gen`): a "forest" of random balls and boxes covering
//! a given fraction of the map, with start and goal kept free. The result is ordinary scene
//! text, validated by the same parser as any scene file.

use std::fmt::Write as _;
use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Scene, SceneError};

/// What `planfig gen forest` was asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct ForestSpec {
    /// 2 or 3.
    pub dim: usize,
    /// Number of obstacles (about half balls, half boxes).
    pub obstacles: usize,
    /// Seed of the ChaCha8 stream that places them.
    pub seed: u64,
    /// Nominal covered fraction of the map: the obstacles' areas (volumes) add up to this
    /// share of the map's (overlaps make the covered share somewhat smaller).
    pub density: f64,
    /// Side of the square (cubic) map; default 1000.
    pub size: f64,
}

/// Why a forest cannot be generated.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// `--dim` is neither 2 nor 3.
    #[error("--dim must be 2 or 3, not {0}")]
    Dim(usize),
    /// `--obstacles` out of range.
    #[error("--obstacles must be between 1 and {MAX_OBSTACLES}, not {0}")]
    Obstacles(usize),
    /// `--density` out of range.
    #[error("--density must be a number in (0, {MAX_DENSITY}], not {0}")]
    Density(f64),
    /// `--size` out of range.
    #[error("--size must be a number in [1, 1e9], not {0}")]
    Size(f64),
    /// No free spot for an obstacle after many tries (the density is too high near the
    /// start and goal).
    #[error("could not place obstacle {0} away from the start and goal; lower --density")]
    Crowded(usize),
    /// The generated text failed validation (a bug; reported, never written).
    #[error("generated scene is invalid: {0}")]
    Invalid(#[from] SceneError),
}

/// Most obstacles a generated scene may hold (its file stays well under the 64 MiB limit).
pub const MAX_OBSTACLES: usize = 200_000;
/// Highest nominal density.
pub const MAX_DENSITY: f64 = 0.6;

/// An obstacle of the forest: a ball (centre, radius) or a box (min, max).
enum Shape {
    Ball(Vec<f64>, f64),
    Box(Vec<f64>, Vec<f64>),
}

/// The forest scene's text and the validated scene it parses to.
pub fn forest(spec: &ForestSpec) -> Result<(String, Scene), GenerateError> {
    let d = spec.dim;
    if d != 2 && d != 3 {
        return Err(GenerateError::Dim(d));
    }
    if spec.obstacles == 0 || spec.obstacles > MAX_OBSTACLES {
        return Err(GenerateError::Obstacles(spec.obstacles));
    }
    if !(spec.density > 0.0 && spec.density <= MAX_DENSITY) {
        return Err(GenerateError::Density(spec.density));
    }
    if !(1.0..=1e9).contains(&spec.size) {
        return Err(GenerateError::Size(spec.size));
    }
    let l = spec.size;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    // Relative sizes in [0.5, 1.5], then one scale so the volumes add up to density × L^d.
    let rel: Vec<(bool, f64)> = (0..spec.obstacles)
        .map(|i| (i % 2 == 0, 0.5 + rng.random::<f64>()))
        .collect();
    let unit_ball = if d == 2 {
        std::f64::consts::PI
    } else {
        4.0 / 3.0 * std::f64::consts::PI
    };
    // A ball of radius s has volume unit_ball · s^d; a box of side 2s has (2s)^d.
    let unit: f64 = rel
        .iter()
        .map(|&(ball, s)| {
            let v = if ball { unit_ball } else { 2f64.powi(d as i32) };
            v * s.powi(d as i32)
        })
        .sum();
    let scale = (spec.density * l.powi(d as i32) / unit).powf(1.0 / d as f64);
    let (start, goal) = endpoints(d, l);
    let step = l / 50.0;
    let mut shapes = Vec::with_capacity(spec.obstacles);
    for (i, &(ball, s)) in rel.iter().enumerate() {
        let half = s * scale;
        let mut placed = None;
        for _ in 0..1000 {
            let c: Vec<f64> = (0..d).map(|_| rng.random::<f64>() * l).collect();
            // Keep a step's room around start and goal (measured to the bounding box).
            let clear = |p: &[f64]| {
                let gap2: f64 = (0..d)
                    .map(|a| ((p[a] - c[a]).abs() - half).max(0.0).powi(2))
                    .sum();
                gap2 > step * step
            };
            if clear(&start) && clear(&goal) {
                placed = Some(c);
                break;
            }
        }
        let c = placed.ok_or(GenerateError::Crowded(i))?;
        shapes.push(if ball {
            Shape::Ball(c, half)
        } else {
            let lo = c.iter().map(|x| x - half).collect();
            let hi = c.iter().map(|x| x + half).collect();
            Shape::Box(lo, hi)
        });
    }
    let text = scene_text(spec, &start, &goal, step, &shapes);
    let scene = Scene::parse(&text, Path::new("<generated forest>"))?;
    Ok((text, scene))
}

fn endpoints(d: usize, l: f64) -> (Vec<f64>, Vec<f64>) {
    let mut start = vec![0.05 * l; d];
    let mut goal = vec![0.95 * l; d];
    if d == 3 {
        start[2] = 0.1 * l;
        goal[2] = 0.9 * l;
    }
    (start, goal)
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

fn scene_text(
    spec: &ForestSpec,
    start: &[f64],
    goal: &[f64],
    step: f64,
    shapes: &[Shape],
) -> String {
    let d = spec.dim;
    let name = format!("forest-{d}d-{}-s{}", spec.obstacles, spec.seed);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# Generated by `planfig gen forest --dim {d} --obstacles {} --seed {} --density {} \
         --size {}`.",
        spec.obstacles, spec.seed, spec.density, spec.size
    );
    let _ = writeln!(t, "name = \"{name}\"");
    let _ = writeln!(
        t,
        "title = \"Forest: {} obstacles, density {}, seed {}\"",
        spec.obstacles, spec.density, spec.seed
    );
    let _ = writeln!(t, "dim = {d}");
    let _ = writeln!(
        t,
        "bounds = {{ min = {}, max = {} }}",
        list(&vec![0.0; d]),
        list(&vec![spec.size; d])
    );
    let _ = writeln!(t, "start = {}", list(start));
    let _ = writeln!(t, "goal = {}", list(goal));
    let _ = writeln!(t, "\n[planner]\nstep = {step:?}\nmax_iterations = 1000000");
    let _ = writeln!(
        t,
        "\n[experiment]\nplanners = [\"rrt\", \"improved\"]\nruns = 20\nseed = 1"
    );
    let ball = if d == 2 { "circle" } else { "sphere" };
    for s in shapes {
        match s {
            Shape::Ball(c, r) => {
                let _ = writeln!(
                    t,
                    "\n[[obstacle]]\nshape = \"{ball}\"\ncenter = {}\nradius = {r:?}",
                    list(c)
                );
            }
            Shape::Box(lo, hi) => {
                let _ = writeln!(
                    t,
                    "\n[[obstacle]]\nshape = \"box\"\nmin = {}\nmax = {}",
                    list(lo),
                    list(hi)
                );
            }
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ObstacleSpec;

    fn spec(dim: usize, n: usize, density: f64) -> ForestSpec {
        ForestSpec {
            dim,
            obstacles: n,
            seed: 7,
            density,
            size: 1000.0,
        }
    }

    fn volume(o: &ObstacleSpec) -> f64 {
        match o {
            ObstacleSpec::Ball { center, radius } if center.len() == 2 => {
                std::f64::consts::PI * radius * radius
            }
            ObstacleSpec::Ball { radius, .. } => 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
            ObstacleSpec::Box { min, max, .. } => min.iter().zip(max).map(|(a, b)| b - a).product(),
            ObstacleSpec::Cylinder { .. } => unreachable!("forests have no cylinders"),
        }
    }

    #[test]
    fn forests_have_the_count_the_density_and_free_endpoints() {
        for (dim, n, density) in [(2, 500, 0.2), (3, 300, 0.1)] {
            let (text, scene) = forest(&spec(dim, n, density)).unwrap();
            assert_eq!(scene.obstacles.len(), n);
            let total: f64 = scene.obstacles.iter().map(volume).sum();
            let share = total / 1000f64.powi(dim as i32);
            assert!((share - density).abs() < 1e-9 * density, "{share}");
            let world = match dim {
                2 => scene
                    .world::<2>()
                    .point_free(&crate::scene::to_point(&scene.start)),
                _ => scene
                    .world::<3>()
                    .point_free(&crate::scene::to_point(&scene.start)),
            };
            assert!(world, "the start is free");
            // The text is an ordinary scene file.
            assert_eq!(
                Scene::parse(&text, Path::new("x")).unwrap().obstacles.len(),
                n
            );
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_text() {
        let a = forest(&spec(2, 50, 0.2)).unwrap().0;
        assert_eq!(a, forest(&spec(2, 50, 0.2)).unwrap().0);
        let mut other = spec(2, 50, 0.2);
        other.seed = 8;
        assert_ne!(a, forest(&other).unwrap().0);
    }

    #[test]
    fn bad_specs_are_errors() {
        assert!(matches!(
            forest(&spec(4, 5, 0.1)),
            Err(GenerateError::Dim(4))
        ));
        assert!(matches!(
            forest(&spec(2, 0, 0.1)),
            Err(GenerateError::Obstacles(0))
        ));
        assert!(matches!(
            forest(&spec(2, 5, 0.9)),
            Err(GenerateError::Density(_))
        ));
        assert!(matches!(
            forest(&spec(2, 5, f64::NAN)),
            Err(GenerateError::Density(_))
        ));
        let mut s = spec(2, 5, 0.1);
        s.size = f64::INFINITY;
        assert!(matches!(forest(&s), Err(GenerateError::Size(_))));
    }
}
