//! Unit tests of `claim.rs`.

use super::*;

fn owner(pid: u32) -> Owner {
    Owner {
        host: "h".into(),
        pid,
    }
}

fn age(path: &Path, by: Duration) {
    let f = fs::OpenOptions::new().write(true).open(path).unwrap();
    f.set_modified(SystemTime::now() - by).unwrap();
}

/// One claim at a time; a released claim can be claimed again.
#[test]
fn a_claim_excludes_others_until_released() {
    let dir = tempfile::tempdir().unwrap();
    let path = claim_path(dir.path(), "r");
    let times = ClaimTimes::new(Duration::from_secs(60));
    let Attempt::Claimed(a) = try_claim(&path, &owner(1), times, &mut |_| {}).unwrap() else {
        panic!("first claim failed")
    };
    match try_claim(&path, &owner(2), times, &mut |_| panic!("not stale")).unwrap() {
        Attempt::Held(h) => assert_eq!(h.by, "h:1"),
        Attempt::Claimed(_) => panic!("claimed twice"),
    }
    a.release();
    assert!(!path.exists());
    assert!(matches!(
        try_claim(&path, &owner(2), times, &mut |_| {}).unwrap(),
        Attempt::Claimed(_)
    ));
}

/// A claim past its staleness is taken over; its old holder sees it lost at its next
/// heartbeat, and its release leaves the new claim alone.
#[test]
fn a_stale_claim_is_taken_over_and_its_holder_notices() {
    let dir = tempfile::tempdir().unwrap();
    let path = claim_path(dir.path(), "r");
    let times = ClaimTimes {
        stale: Duration::from_secs(30),
        heartbeat: Duration::from_millis(50),
    };
    let Attempt::Claimed(old) = try_claim(&path, &owner(1), times, &mut |_| {}).unwrap() else {
        panic!()
    };
    // Not stale yet.
    assert!(matches!(
        try_claim(&path, &owner(2), times, &mut |_| {}).unwrap(),
        Attempt::Held(_)
    ));
    // Pretend the holder's heartbeats stopped 31 s ago (the heartbeat thread may refresh
    // it in between: age it until the take-over happens).
    let mut from = Vec::new();
    let new = loop {
        age(&path, Duration::from_secs(31));
        match try_claim(&path, &owner(2), times, &mut |h| from.push(h.by.clone())).unwrap() {
            Attempt::Claimed(c) => break c,
            Attempt::Held(_) => continue,
        }
    };
    assert_eq!(from, ["h:1"]);
    let deadline = std::time::Instant::now() + Duration::from_secs(10);
    while !old.lost() {
        assert!(
            std::time::Instant::now() < deadline,
            "the old holder never noticed"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    old.release();
    assert_eq!(
        holder(&path).unwrap().unwrap().by,
        "h:2",
        "the new claim stays"
    );
    drop(new);
    assert!(!path.exists());
    let leftovers: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// Many threads race for one run: exactly one wins.
/// A claim of a process of this host that is gone is taken over at once; one of another
/// host (whose processes cannot be seen) only when stale.
#[test]
fn a_claim_of_a_dead_process_here_is_taken_over_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let path = claim_path(dir.path(), "phototaxis-unipolar-00");
    let times = ClaimTimes::new(Duration::from_secs(600));
    let me = Owner::this_process();
    // pid_max is at most 2^22 on Linux: this pid cannot be running.
    let dead = Owner {
        pid: 4_194_304 + 7,
        ..me.clone()
    };
    let elsewhere = Owner {
        host: format!("{}-other", me.host),
        ..dead.clone()
    };
    let Attempt::Claimed(c) = try_claim(&path, &elsewhere, times, &mut |_| {}).unwrap() else {
        panic!("free")
    };
    std::mem::forget(c); // the holder "dies" without releasing
    assert!(matches!(
        try_claim(&path, &me, times, &mut |_| panic!(
            "another host's claim is not stale"
        ))
        .unwrap(),
        Attempt::Held(_)
    ));
    fs::remove_file(&path).unwrap();
    let Attempt::Claimed(c) = try_claim(&path, &dead, times, &mut |_| {}).unwrap() else {
        panic!("free")
    };
    std::mem::forget(c);
    let mut took = None;
    let got = try_claim(&path, &me, times, &mut |h| took = Some(h.by.clone())).unwrap();
    assert!(matches!(got, Attempt::Claimed(_)), "{got:?}");
    assert_eq!(took, Some(format!("{}:{}", dead.host, dead.pid)));
}

/// The claim a dead holder left on a complete run is removed; a live holder's is kept.
#[test]
fn a_left_over_claim_of_a_dead_process_is_cleared() {
    let dir = tempfile::tempdir().unwrap();
    let path = claim_path(dir.path(), "tmaze-bipolar-01");
    let stale = Duration::from_secs(600);
    let me = Owner::this_process();
    let dead = Owner {
        pid: 4_194_304 + 9,
        ..me.clone()
    };
    assert_eq!(
        clear_left_over(&path, &me, stale).unwrap(),
        None,
        "no claim"
    );
    let Attempt::Claimed(live) =
        try_claim(&path, &me, ClaimTimes::new(stale), &mut |_| {}).unwrap()
    else {
        panic!("free")
    };
    let other = Owner {
        pid: me.pid + 1,
        ..me.clone()
    };
    // This process is alive: its claim stays, whoever looks.
    assert_eq!(clear_left_over(&path, &other, stale).unwrap(), None);
    assert!(path.exists());
    live.release();
    let Attempt::Claimed(c) = try_claim(&path, &dead, ClaimTimes::new(stale), &mut |_| {}).unwrap()
    else {
        panic!("free")
    };
    std::mem::forget(c);
    let cleared = clear_left_over(&path, &me, stale).unwrap();
    assert_eq!(
        cleared.map(|h| h.by),
        Some(format!("{}:{}", dead.host, dead.pid))
    );
    assert!(!path.exists());
}

#[test]
fn exactly_one_of_many_racers_wins() {
    let dir = tempfile::tempdir().unwrap();
    let path = claim_path(dir.path(), "r");
    let times = ClaimTimes::new(Duration::from_secs(60));
    let claims: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|pid| {
                let path = &path;
                s.spawn(move || try_claim(path, &owner(pid), times, &mut |_| {}).unwrap())
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let won = claims
        .iter()
        .filter(|a| matches!(a, Attempt::Claimed(_)))
        .count();
    assert_eq!(won, 1);
}

#[test]
fn heartbeat_is_a_tenth_of_staleness_within_bounds() {
    let hb = |s| ClaimTimes::new(Duration::from_secs(s)).heartbeat.as_secs();
    assert_eq!((hb(5), hb(100), hb(6000)), (1, 10, 60));
}
