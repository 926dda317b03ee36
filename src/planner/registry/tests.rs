use super::*;

#[test]
fn registry_is_consistent() {
    let ids = PlannerId::builtins();
    for (i, p) in BUILTINS.iter().enumerate() {
        assert_eq!(ids[i].info(), p);
        assert_eq!(Builtin::ALL[i].id(), ids[i]);
        assert_eq!(ids[i].builtin(), Some(Builtin::ALL[i]));
        assert_eq!(p.name.parse::<PlannerId>(), Ok(ids[i]));
        // serde and the registry agree on the name.
        assert_eq!(
            serde_json::to_string(&ids[i]).unwrap(),
            format!("\"{}\"", p.name)
        );
        for q in &BUILTINS[i + 1..] {
            assert_ne!(p.stream_id, q.stream_id, "streams must differ");
            assert_ne!(p.name, q.name);
            assert_ne!(p.color, q.color);
        }
        // Built-ins sort in registry order.
        if i > 0 {
            assert!(ids[i - 1] < ids[i]);
        }
    }
    assert!(
        "nope"
            .parse::<PlannerId>()
            .unwrap_err()
            .contains("rrt, improved")
    );
}

#[test]
fn declared_planners_are_interned_and_resolved() {
    let a = PlannerId::declared("reg-test-a", Some("A"), None, Stopping::Anytime, &[]);
    let again = PlannerId::declared("reg-test-a", Some("A"), None, Stopping::Anytime, &[]);
    assert_eq!(a, again);
    assert_eq!(a.builtin(), None);
    assert_eq!(a.label(), "A");
    assert_eq!(a.info().color, PALETTE[0]);
    assert!(a.stream_id() > 5);
    assert_eq!("reg-test-a".parse::<PlannerId>(), Ok(a));
    // Declared planners sort after every built-in.
    assert!(PlannerId::INFORMED_RRT_STAR < a);
    // The next one without a colour skips the taken ones.
    let b = PlannerId::declared(
        "reg-test-b",
        None,
        None,
        Stopping::FirstSolution,
        &[PALETTE[0], PALETTE[1]],
    );
    assert_eq!(b.info().color, PALETTE[2]);
    assert_eq!(b.label(), "reg-test-b");
    // Negative control: a different label is a different planner.
    let other = PlannerId::declared("reg-test-a", Some("Other"), None, Stopping::Anytime, &[]);
    assert_ne!(a, other);
}

#[test]
fn a_set_in_scope_wins_over_a_builtin_name() {
    let theirs = PlannerId::intern(&Declared {
        name: "rrt",
        label: "RRT",
        ompl_name: "RRT",
        stream_id: 99,
        color: 0x123456,
        tree_color: (0x654321, 100),
        stopping: Stopping::FirstSolution,
    });
    assert_ne!(theirs, PlannerId::RRT);
    let set = Planners::of([theirs]);
    assert_eq!(set.scope(|| "rrt".parse::<PlannerId>()), Ok(theirs));
    // Outside the scope, the built-in.
    assert_eq!("rrt".parse::<PlannerId>(), Ok(PlannerId::RRT));
    // The set round-trips through JSON, each planner to itself.
    let json = serde_json::to_string(&Planners::of([theirs, PlannerId::RRT_STAR])).unwrap();
    let back: Planners = serde_json::from_str(&json).unwrap();
    assert_eq!(back, Planners::of([theirs, PlannerId::RRT_STAR]));
    assert!(json.contains("\"color\":\"#123456\""), "{json}");
    let bad = json.replace("#123456", "123456");
    assert!(serde_json::from_str::<Planners>(&bad).is_err());
}
