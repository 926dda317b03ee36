//! The nearest-neighbour index returns exactly what the linear scan returns (the smallest
//! index among the nodes at minimum distance), on point sets full of duplicates and
//! ulp-clustered coordinates, and stays shallow whatever the insertion order.

use std::path::Path;

use nalgebra::SVector;
use planfig::geometry::Point;
use planfig::planner::nearest::{NearestIndex, dist2, linear_nearest};
use planfig::planner::{Builtin, plan};
use planfig::scene::Scene;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `x` moved by `k` units in the last place (`x` positive).
fn ulps(x: f64, k: i64) -> f64 {
    f64::from_bits(x.to_bits().wrapping_add_signed(k))
}

/// Coordinates that collide: a few shared values, values a few ulps apart, a cluster of
/// width 1e-12 (the tiny-step case), and some spread-out ones.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![1.0, 10.0, 37.5, 100.0]),
        3 => (prop::sample::select(vec![1.0, 10.0, 37.5]), -3i64..=3)
            .prop_map(|(x, k)| ulps(x, k)),
        2 => (0.0..1.0f64).prop_map(|t| 10.0 + t * 1e-12),
        2 => -100.0..100.0f64,
    ]
}

fn point<const D: usize>() -> impl Strategy<Value = Point<D>> {
    prop::array::uniform::<_, D>(coord()).prop_map(SVector::from)
}

/// Node lists in which about a third of the nodes copy an earlier node exactly.
fn nodes<const D: usize>(max: usize) -> impl Strategy<Value = Vec<Point<D>>> {
    prop::collection::vec(
        (point::<D>(), prop::option::weighted(0.35, any::<usize>())),
        1..max,
    )
    .prop_map(|raw| {
        let mut out: Vec<Point<D>> = Vec::with_capacity(raw.len());
        for (p, copy) in raw {
            out.push(match copy {
                Some(j) if !out.is_empty() => out[j % out.len()],
                _ => p,
            });
        }
        out
    })
}

/// Grows the node list one node at a time, as a planner does, and after every insertion
/// compares `answer` with the linear scan on one query (cycling through `queries` and the
/// nodes themselves); at the end, on every query. Returns the first disagreement.
fn first_disagreement<const D: usize>(
    all: &[Point<D>],
    queries: &[Point<D>],
    threshold: usize,
    answer: impl Fn(&NearestIndex<D>, &[Point<D>], &Point<D>) -> usize,
) -> Option<String> {
    let mut index = NearestIndex::<D>::with_threshold(threshold);
    let mut grown = Vec::new();
    let check = |index: &NearestIndex<D>, grown: &[Point<D>], q: &Point<D>| {
        let (got, want) = (answer(index, grown, q), linear_nearest(grown, q));
        (got != want).then(|| format!("{} nodes, q {q:?}: got {got}, want {want}", grown.len()))
    };
    for (k, p) in all.iter().enumerate() {
        grown.push(*p);
        index.inserted(&grown);
        let q = if k % 2 == 0 {
            queries[k % queries.len()]
        } else {
            all[(k * 7) % all.len()]
        };
        if let Some(e) = check(&index, &grown, &q) {
            return Some(e);
        }
    }
    queries
        .iter()
        .chain(all)
        .find_map(|q| check(&index, &grown, q))
}

fn indexed<const D: usize>(index: &NearestIndex<D>, nodes: &[Point<D>], q: &Point<D>) -> usize {
    index.nearest(nodes, q)
}

/// The wrong tie rule: the *last* node at minimum distance.
fn last_at_minimum<const D: usize>(_: &NearestIndex<D>, nodes: &[Point<D>], q: &Point<D>) -> usize {
    let best = nodes[linear_nearest(nodes, q)];
    let d = dist2(&best, q);
    nodes.iter().rposition(|p| dist2(p, q) == d).unwrap_or(0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn index_equals_linear_scan_2d(
        all in nodes::<2>(400),
        queries in prop::collection::vec(point::<2>(), 1..16),
        threshold in 1usize..48,
    ) {
        let e = first_disagreement(&all, &queries, threshold, indexed);
        prop_assert!(e.is_none(), "{}", e.unwrap_or_default());
    }

    #[test]
    fn index_equals_linear_scan_3d(
        all in nodes::<3>(400),
        queries in prop::collection::vec(point::<3>(), 1..16),
        threshold in 1usize..48,
    ) {
        let e = first_disagreement(&all, &queries, threshold, indexed);
        prop_assert!(e.is_none(), "{}", e.unwrap_or_default());
    }
}

/// Negative control: on the same generated data, a search with the wrong tie rule is caught,
/// so the property above really exercises ties.
#[test]
fn the_property_catches_a_wrong_tie_rule() {
    let mut runner = TestRunner::deterministic();
    let strategy = (nodes::<2>(400), prop::collection::vec(point::<2>(), 1..16));
    let mut caught = 0;
    for _ in 0..20 {
        let (all, queries) = strategy.new_tree(&mut runner).unwrap().current();
        assert_eq!(first_disagreement(&all, &queries, 1, indexed), None);
        caught += usize::from(first_disagreement(&all, &queries, 1, last_at_minimum).is_some());
    }
    assert!(
        caught >= 15,
        "only {caught} of 20 cases had a tie to get wrong"
    );
}

#[test]
fn smallest_index_wins_among_exact_duplicates() {
    let a = SVector::from([10.0, 15.0]);
    let mut nodes = vec![SVector::from([90.0, 90.0])];
    nodes.extend(std::iter::repeat_n(a, 5000));
    nodes.push(SVector::from([ulps(10.0, 1), 15.0]));
    let mut index = NearestIndex::<2>::with_threshold(1);
    let mut grown = Vec::new();
    for p in &nodes {
        grown.push(*p);
        index.inserted(&grown);
    }
    assert_eq!(index.nearest(&grown, &a), 1);
    assert_eq!(
        index.nearest(&grown, &SVector::from([11.0, 15.0])),
        nodes.len() - 1
    );
    assert_eq!(index.nearest(&grown, &SVector::from([95.0, 95.0])), 0);
    assert!(index.depth() <= 2 * 13, "depth {}", index.depth());
}

/// Grows an index over `points` and returns its depth.
fn depth_after<const D: usize>(points: impl Iterator<Item = Point<D>>) -> (usize, usize) {
    let mut index = NearestIndex::<D>::with_threshold(1);
    let mut grown = Vec::new();
    for p in points {
        grown.push(p);
        index.inserted(&grown);
    }
    (index.depth(), grown.len())
}

#[test]
fn depth_stays_logarithmic_for_adversarial_orders() {
    let n = 20_000usize;
    // 2·log2(n) = 28.6: a chain, or one leaf per split, would be thousands deep.
    let bound = 2 * (usize::BITS - n.leading_zeros()) as usize;
    let cases: Vec<(&str, Vec<Point<2>>)> = vec![
        (
            "sorted along a line",
            (0..n).map(|i| SVector::from([i as f64, 0.0])).collect(),
        ),
        (
            "one point repeated",
            (0..n).map(|_| SVector::from([10.0, 15.0])).collect(),
        ),
        (
            "a few ulps apart",
            (0..n)
                .map(|i| SVector::from([ulps(10.0, (i % 7) as i64), ulps(15.0, (i % 5) as i64)]))
                .collect(),
        ),
        (
            "outward spiral",
            (0..n)
                .map(|i| {
                    let (r, t) = (1e-4 * i as f64, i as f64 * 0.1);
                    SVector::from([10.0 + r * t.cos(), 15.0 + r * t.sin()])
                })
                .collect(),
        ),
    ];
    for (name, points) in cases {
        let (depth, len) = depth_after(points.into_iter());
        assert_eq!(len, n);
        assert!(depth <= bound, "{name}: depth {depth} > {bound}");
        assert!(
            depth >= 8,
            "{name}: depth {depth}: the tree should have split"
        );
    }
}

/// The case that used to be quadratic: a plan with a 1e-4 step keeps all its nodes within a
/// millimetre of the start, and far-away samples must still be answered exactly and quickly.
#[test]
fn tiny_step_plan_nodes_are_answered_exactly() {
    let mut scene = Scene::load(Path::new("scenes/paper-2d.toml")).expect("shipped scene");
    scene.planner.step = 1e-4;
    scene.planner.max_iterations = 4000;
    let (start, goal) = (
        SVector::from_column_slice(&scene.start),
        SVector::from_column_slice(&scene.goal),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let out = plan(
        Builtin::Rrt,
        &scene.world::<2>(),
        start,
        goal,
        &scene.planner,
        &mut rng,
    );
    let nodes = out.trees[0].nodes.clone();
    assert!(
        out.path.is_none() && nodes.len() > 3000,
        "{} nodes",
        nodes.len()
    );
    let queries: Vec<Point<2>> = (0..200)
        .map(|i| SVector::from([(i * 37 % 100) as f64, (i * 53 % 100) as f64]))
        .collect();
    assert_eq!(first_disagreement(&nodes, &queries, 32, indexed), None);
    let (depth, _) = depth_after(nodes.iter().copied());
    assert!(depth <= 24, "depth {depth}");
}

#[test]
fn careless_callers_get_right_answers_not_panics() {
    let empty: Vec<Point<2>> = Vec::new();
    let mut index = NearestIndex::<2>::with_threshold(0);
    index.inserted(&empty);
    assert_eq!(index.nearest(&empty, &SVector::from([1.0, 2.0])), 0);

    let mut nodes: Vec<Point<2>> = (0..100).map(|i| SVector::from([i as f64, 0.0])).collect();
    index.inserted(&nodes);
    // Pushed without telling the index: still found.
    nodes.push(SVector::from([50.0, 50.0]));
    assert_eq!(index.nearest(&nodes, &SVector::from([50.0, 49.0])), 100);
    // Shrunk: falls back to the scan, then restarts.
    nodes.truncate(10);
    assert_eq!(index.nearest(&nodes, &SVector::from([80.0, 0.0])), 9);
    index.inserted(&nodes);
    assert_eq!(index.nearest(&nodes, &SVector::from([80.0, 0.0])), 9);

    // Non-finite queries and coordinates: whatever the scan says.
    nodes.push(SVector::from([f64::INFINITY, 0.0]));
    nodes.push(SVector::from([f64::NAN, 1.0]));
    index.inserted(&nodes);
    for q in [
        SVector::from([f64::NAN, 0.0]),
        SVector::from([f64::INFINITY, 0.0]),
        SVector::from([f64::NEG_INFINITY, 3.0]),
        SVector::from([1e300, 1e300]),
        SVector::from([3.0, 0.0]),
    ] {
        assert_eq!(
            index.nearest(&nodes, &q),
            linear_nearest(&nodes, &q),
            "{q:?}"
        );
    }
}

/// The `k` smallest `(dist2, index)` pairs by brute force, as a sorted index list.
fn brute_k<const D: usize>(nodes: &[Point<D>], q: &Point<D>, k: usize) -> Vec<usize> {
    let mut v: Vec<(f64, usize)> = nodes
        .iter()
        .enumerate()
        .map(|(i, p)| (dist2(p, q), i))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut out: Vec<usize> = v.into_iter().take(k).map(|x| x.1).collect();
    out.sort_unstable();
    out
}

fn index_k<const D: usize>(
    nodes: &[Point<D>],
    q: &Point<D>,
    k: usize,
    threshold: usize,
) -> Vec<usize> {
    let mut index = NearestIndex::<D>::with_threshold(threshold);
    for n in 1..=nodes.len() {
        index.inserted(&nodes[..n]);
    }
    let mut out = Vec::new();
    index.k_nearest(nodes, q, k, &mut out);
    out.sort_unstable();
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// RRT*'s neighbour sets: the index returns exactly the k smallest (dist2, index)
    /// pairs, duplicates and clustered coordinates included.
    #[test]
    fn k_nearest_equals_brute_force(
        all in nodes::<2>(300),
        queries in prop::collection::vec(point::<2>(), 1..8),
        k in 1usize..80,
        threshold in 1usize..48,
    ) {
        for q in &queries {
            prop_assert_eq!(index_k(&all, q, k, threshold), brute_k(&all, q, k));
        }
    }

    #[test]
    fn k_nearest_equals_brute_force_3d(
        all in nodes::<3>(300),
        queries in prop::collection::vec(point::<3>(), 1..8),
        k in 1usize..80,
    ) {
        for q in &queries {
            prop_assert_eq!(index_k(&all, q, k, 8), brute_k(&all, q, k));
        }
    }
}

/// One index asked again and again as its nodes grow (some nodes not yet told to it), so the
/// radius search that reuses the last k-th distance runs, and has to widen after a query
/// far from the last one.
fn growing_k_matches<const D: usize>(
    all: &[Point<D>],
    queries: &[Point<D>],
    ks: &[usize],
    threshold: usize,
) -> Result<(), TestCaseError> {
    let mut index = NearestIndex::<D>::with_threshold(threshold);
    let mut out = Vec::new();
    for n in 1..=all.len() {
        // Every third node is left to the index's tail scan until the next push.
        if n % 3 != 0 {
            index.inserted(&all[..n]);
        }
        let q = &queries[n % queries.len()];
        let k = ks[n % ks.len()];
        index.k_nearest(&all[..n], q, k, &mut out);
        out.sort_unstable();
        prop_assert_eq!(&out, &brute_k(&all[..n], q, k), "n = {}, k = {}", n, k);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn repeated_k_nearest_on_a_growing_index_equals_brute_force(
        all in nodes::<2>(400),
        queries in prop::collection::vec(point::<2>(), 1..6),
        ks in prop::collection::vec(1usize..60, 1..5),
        threshold in 1usize..64,
    ) {
        growing_k_matches(&all, &queries, &ks, threshold)?;
    }

    #[test]
    fn repeated_k_nearest_on_a_growing_index_equals_brute_force_3d(
        all in nodes::<3>(400),
        queries in prop::collection::vec(point::<3>(), 1..6),
        ks in prop::collection::vec(1usize..60, 1..5),
    ) {
        growing_k_matches(&all, &queries, &ks, 16)?;
    }
}

#[test]
fn k_nearest_negative_control() {
    // A wrong answer (the k farthest) differs from the brute force on a simple set.
    let pts: Vec<Point<2>> = (0..50)
        .map(|i| Point::<2>::new(f64::from(i), 0.0))
        .collect();
    let q = Point::<2>::new(0.0, 0.0);
    let near = index_k(&pts, &q, 5, 8);
    assert_eq!(near, vec![0, 1, 2, 3, 4]);
    assert_ne!(near, brute_k(&pts, &Point::<2>::new(49.0, 0.0), 5));
}

/// k-nearest with NaN and infinite coordinates among ordinary nodes, asked again and again
/// (so the radius rounds run and meet the NaN distances): the same set as the brute force
/// under `total_cmp`, for the index and for the linear scan.
#[test]
fn k_nearest_with_non_finite_nodes_equals_brute_force() {
    let mut all: Vec<Point<2>> = (0..600)
        .map(|i| SVector::from([(i * 37 % 101) as f64, (i * 53 % 97) as f64 * 0.5]))
        .collect();
    all[150] = SVector::from([f64::NAN, 1.0]);
    all[300] = SVector::from([2.0, f64::NAN]);
    all[450] = SVector::from([f64::INFINITY, 0.0]);
    let queries = [
        SVector::from([10.0, 10.0]),
        SVector::from([50.0, 20.0]),
        SVector::from([90.0, 40.0]),
    ];
    for threshold in [usize::MAX, 64] {
        let mut index = NearestIndex::<2>::with_threshold(threshold);
        let mut out = Vec::new();
        for n in 1..=all.len() {
            index.inserted(&all[..n]);
            let (q, k) = (&queries[n % 3], 1 + n % 40);
            index.k_nearest(&all[..n], q, k, &mut out);
            out.sort_unstable();
            assert_eq!(
                out,
                brute_k(&all[..n], q, k),
                "n = {n}, k = {k}, threshold {threshold}"
            );
        }
    }
}

/// 6D node lists as an arm's joint space gives them: the same colliding coordinates.
fn nodes6(max: usize) -> impl Strategy<Value = Vec<Point<6>>> {
    nodes::<6>(max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// The linear phase (no k-d tree: the vector scan over the copied nodes, four to a
    /// block, with the half-way give-up of 6 axes) against the plain scan, in 2D and 6D.
    #[test]
    fn the_linear_phase_equals_the_plain_scan(
        all6 in nodes6(300),
        q6 in prop::collection::vec(point::<6>(), 1..16),
        all2 in nodes::<2>(300),
        q2 in prop::collection::vec(point::<2>(), 1..16),
    ) {
        let e = first_disagreement(&all6, &q6, usize::MAX, indexed);
        prop_assert!(e.is_none(), "{}", e.unwrap_or_default());
        let e = first_disagreement(&all2, &q2, usize::MAX, indexed);
        prop_assert!(e.is_none(), "{}", e.unwrap_or_default());
    }
}

/// Negative control of the linear phase's property: on the same kind of 6D data, the wrong
/// tie rule is caught (the lists hold ties across the scan's lanes to get wrong).
#[test]
fn the_linear_phase_property_catches_a_wrong_tie_rule() {
    let mut runner = TestRunner::deterministic();
    let strategy = (nodes6(300), prop::collection::vec(point::<6>(), 1..16));
    let mut caught = 0;
    for _ in 0..20 {
        let (all, queries) = strategy.new_tree(&mut runner).unwrap().current();
        assert_eq!(
            first_disagreement(&all, &queries, usize::MAX, indexed),
            None
        );
        let wrong = first_disagreement(&all, &queries, usize::MAX, last_at_minimum);
        caught += usize::from(wrong.is_some());
    }
    assert!(
        caught >= 15,
        "only {caught} of 20 cases had a tie to get wrong"
    );
}
