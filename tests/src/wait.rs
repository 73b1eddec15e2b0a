//! Waiting on the graph in tests: a future with a time limit ([`within`]) and a match wait
//! made again until it resolves ([`settle`]).

use std::time::{Duration, Instant};

use futures::FutureExt;

use crate::graph::STARTUP;

/// `fut`'s value, or `None` once `limit` has passed.
pub async fn within<T>(limit: Duration, fut: impl std::future::Future<Output = T>) -> Option<T> {
    futures::select! {
        v = fut.fuse() => Some(v),
        _ = FutureExt::fuse(smol::Timer::after(limit)) => None,
    }
}

/// `fut()` made afresh every 250 ms until it resolves (ros2-client's match waits can miss an
/// event, see evolver_graph::worker), at most [`STARTUP`]; panics naming `what` after that.
pub async fn settle<F: std::future::Future<Output = ()>>(what: &str, fut: impl Fn() -> F) {
    let deadline = Instant::now() + STARTUP;
    while within(Duration::from_millis(250), fut()).await.is_none() {
        assert!(
            Instant::now() < deadline,
            "{what} not matched within {STARTUP:?}"
        );
    }
}
