//! DDS Security works here at all (issue 12): with a keystore made by
//! `scripts/security/create_keystore.sh` / `create_enclave.sh`, two secured participants
//! (enclaves `/talker`, `/listener`, SROS2's governance: authenticated participants only,
//! data encrypted) exchange `cmd_vel` on loopback; an unsecured participant on the same domain
//! receives none of it, and what it publishes on that topic never reaches the secured
//! listener.
//!
//! In-process participants inside a loopback-only namespace; needs openssl and the feature
//! `security` (`cargo test -p graph_tests --features security --test security_talk`).
#![cfg(feature = "security")]

use std::time::{Duration, Instant};

use graph_runtime::{GraphNode, GraphOptions, SecurityOptions, SecurityStrategy};
use graph_tests::security::Keystore;
use graph_tests::{domains, require_loopback_netns};
use snn_msgs::{topics, Twist, Vector3};

const DOMAIN: u16 = domains::SECURE_TALK;

fn secured(name: &str, keystore: &Keystore, enclave: &str) -> GraphOptions {
    let mut opts = GraphOptions::new(name).with_domain_id(Some(DOMAIN));
    opts.security = SecurityOptions {
        enabled: true,
        strategy: SecurityStrategy::Enforce,
        keystore: Some(keystore.path().to_owned()),
        enclave_override: Some(enclave.to_owned()),
        enclave_arg: None,
    };
    opts
}

fn twist(x: f64) -> Twist {
    Twist {
        linear: Vector3 { x, y: 0.0, z: 0.0 },
        angular: Vector3::default(),
    }
}

#[test]
fn secured_participants_talk_and_an_unsecured_one_hears_nothing() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let ks = Keystore::create(DOMAIN, &[("/talker", None), ("/listener", None)]);
    let mut talker = GraphNode::start(&secured("talker", &ks, "/talker")).unwrap();
    let mut listener = GraphNode::start(&secured("listener", &ks, "/listener")).unwrap();
    let mut outsider =
        GraphNode::start(&GraphOptions::new("outsider").with_domain_id(Some(DOMAIN))).unwrap();
    let publisher = talker.publish_to(&topics::CMD_VEL).unwrap();
    let heard = listener.subscribe_to(&topics::CMD_VEL).unwrap();
    let overheard = outsider.subscribe_to(&topics::CMD_VEL).unwrap();
    let forged = outsider.publish_to(&topics::CMD_VEL).unwrap();

    // The secured pair: authentication, then matching, then data (x = 1.0).
    let deadline = Instant::now() + Duration::from_secs(30);
    let mut got = None;
    while got.is_none() {
        assert!(
            Instant::now() < deadline,
            "the secured listener got nothing in 30 s: authentication or access control failed"
        );
        publisher.publish(twist(1.0)).unwrap();
        forged.publish(twist(-7.0)).unwrap();
        std::thread::sleep(Duration::from_millis(100));
        while let Ok(Some((msg, _))) = heard.take() {
            assert_eq!(
                msg.linear.x, 1.0,
                "the secured listener took the outsider's message"
            );
            got = Some(msg);
        }
    }
    let t_matched = Instant::now();
    eprintln!(
        "secured pair talking {:?} after start",
        t_matched - (deadline - Duration::from_secs(30))
    );
    // Two more seconds of both publishing: the outsider hears nothing, the listener gets only
    // the talker's messages.
    let mut talker_count = 0;
    while t_matched.elapsed() < Duration::from_secs(2) {
        publisher.publish(twist(1.0)).unwrap();
        forged.publish(twist(-7.0)).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        while let Ok(Some((msg, _))) = heard.take() {
            assert_eq!(
                msg.linear.x, 1.0,
                "the outsider's message reached the listener"
            );
            talker_count += 1;
        }
        if let Ok(Some((msg, _))) = overheard.take() {
            panic!("the unsecured participant received {msg:?}");
        }
    }
    assert!(talker_count > 10, "only {talker_count} messages in 2 s");
    drop((publisher, heard, overheard, forged));
}
