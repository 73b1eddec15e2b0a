use super::*;
use ros2_client::NodeName;
use std::future::Future;

#[test]
fn names_resolve_to_ros_2_dds_topic_names() {
    let root = NodeName::new("/", "sim").unwrap();
    assert_eq!(
        resolve_name("/", "cmd_vel")
            .unwrap()
            .to_dds_name("rt", &root, ""),
        "rt/cmd_vel"
    );
    let w0 = NodeName::new("/w0", "sim").unwrap();
    assert_eq!(
        resolve_name("/w0", "ps0")
            .unwrap()
            .to_dds_name("rt", &w0, ""),
        "rt/w0/ps0"
    );
    assert_eq!(
        resolve_name("/", "snn_controller/set_genome")
            .unwrap()
            .to_dds_name("rr", &root, "Reply"),
        "rr/snn_controller/set_genomeReply"
    );
    assert_eq!(
        resolve_name("/w0", "/epuck/cmd_vel")
            .unwrap()
            .to_dds_name("rt", &w0, ""),
        "rt/epuck/cmd_vel"
    );
    assert!(resolve_name("/w0", "bad name").is_err());
}

#[test]
fn the_first_poll_is_signalled_after_it_returned_and_only_once() {
    use std::sync::atomic::{AtomicU32, Ordering};
    use std::sync::Arc;
    let polls = Arc::new(AtomicU32::new(0));
    let (tx, rx) = std::sync::mpsc::channel();
    let counted = polls.clone();
    // Pending twice, then ready: three polls.
    let fut = futures::future::poll_fn(move |cx| {
        let n = counted.fetch_add(1, Ordering::SeqCst) + 1;
        if n < 3 {
            cx.waker().wake_by_ref();
            std::task::Poll::Pending
        } else {
            std::task::Poll::Ready(n)
        }
    });
    let mut wrapped = SignalFirstPoll::new(fut, tx);
    let waker = futures::task::noop_waker();
    let mut cx = std::task::Context::from_waker(&waker);
    assert!(rx.try_recv().is_err(), "signalled before any poll");
    assert!(std::pin::Pin::new(&mut wrapped).poll(&mut cx).is_pending());
    assert_eq!(polls.load(Ordering::SeqCst), 1);
    rx.try_recv().expect("signalled after the first poll");
    assert!(std::pin::Pin::new(&mut wrapped).poll(&mut cx).is_pending());
    assert_eq!(
        std::pin::Pin::new(&mut wrapped).poll(&mut cx),
        std::task::Poll::Ready(3)
    );
    assert!(rx.try_recv().is_err(), "signalled more than once");
}
