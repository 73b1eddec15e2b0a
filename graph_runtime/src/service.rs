//! Service calls and replies that survive what DDS does to them.
//!
//! A ROS 2 service over DDS is two topics with no handshake between them, so two things can go
//! wrong that rclcpp and rclpy users meet too, and that this module deals with once for every
//! node and client of the project:
//!
//! - **A reply can be lost for good.** The reply writer is reliable but *volatile*: rustdds marks
//!   every sample written before a reader matched as a GAP for that reader
//!   (`Writer::matched_reader_update`). A client that found the server a moment before the
//!   server found the client's reply reader gets no answer to that request, however long it
//!   waits. [`call_idempotent`] sends such a request again, with a growing interval, and takes the
//!   answer to any of its copies; use it only for requests whose repetition changes nothing
//!   (`set_genome` with the same genome, `reset`).
//! - **A reply can fail.** A reliable writer blocks when a matched reader stopped acknowledging
//!   (a client that was killed stays matched until its participant's lease ends); after the
//!   QoS's blocking time the write fails. [`reply`] turns that into a warning: the node keeps
//!   serving, and the client asks again.
//!
//! What a transport limit looks like to a user: a request larger than what the receiving
//! socket holds at once (rustdds asks for an 8 MiB `SO_RCVBUF`; Linux caps it at
//! `net.core.rmem_max`) loses fragments on loopback, and rustdds repairs them a few at a time,
//! so a 10 MB request arrives after tens of seconds (measured in `tests/controller_bad_input.rs`).
//! Reliable delivery is in order *per writer*, so until then only that client's later requests
//! wait behind it; other clients are served as usual. The project's own clients never send a
//! genome over `MAX_GENOME_JSON_BYTES` (the node would refuse it anyway).

use std::time::{Duration, Instant};

use ros2_client::service::RmwRequestId;
use ros2_client::{Client, Message};

use crate::ServiceServer;

/// Why an idempotent call got no answer.
#[derive(Debug, thiserror::Error)]
pub enum CallError {
    /// No copy of the request was answered within the limit.
    #[error("{service}: no answer to {copies} copies of the request in {seconds:.1} s")]
    Unanswered {
        /// The service's name, for the message.
        service: String,
        /// How many copies were sent.
        copies: u32,
        /// The limit.
        seconds: f64,
    },
    /// DDS refused to send the request or to read the answer.
    #[error("{service}: {reason}")]
    Dds {
        /// The service's name.
        service: String,
        /// ros2-client's error.
        reason: String,
    },
}

/// How [`call_idempotent`] spaces the copies of a request.
#[derive(Debug, Clone, Copy)]
pub struct Resend {
    /// Wait for an answer this long before the first copy is sent again.
    pub first: Duration,
    /// Each further wait is twice the one before, up to this.
    pub longest: Duration,
    /// No answer within this long in all: the call fails.
    pub limit: Duration,
}

impl Resend {
    /// Copies after 250 ms, 500 ms, 1 s, then every 2 s, for at most `limit` in all.
    pub fn within(limit: Duration) -> Resend {
        Resend {
            first: Duration::from_millis(250),
            longest: Duration::from_secs(2),
            limit,
        }
    }
}

/// Calls `service` with `request`, sending it again while no answer comes (see [`Resend`]).
///
/// Only for requests that mean the same when they arrive twice: an answer to an earlier copy
/// that comes while a later one is awaited is dropped by ros2-client (it is "someone else's"),
/// and the later copy's answer is taken instead.
pub async fn call_idempotent<Req, Resp>(
    client: &Client<Req, Resp>,
    service: &str,
    request: &Req,
    resend: Resend,
) -> Result<Resp, CallError>
where
    Req: Message + Clone + 'static,
    Resp: Message + 'static,
{
    let start = Instant::now();
    let mut wait = resend.first;
    let mut copies = 0;
    let mut sent: Vec<RmwRequestId> = Vec::new();
    loop {
        let left = resend.limit.saturating_sub(start.elapsed());
        if left.is_zero() {
            return Err(CallError::Unanswered {
                service: service.to_owned(),
                copies,
                seconds: resend.limit.as_secs_f64(),
            });
        }
        let id = client
            .async_send_request(request.clone())
            .await
            .map_err(|e| CallError::Dds {
                service: service.to_owned(),
                reason: format!("sending the request: {e:?}"),
            })?;
        copies += 1;
        sent.push(id);
        let answer = answer_to_any(client, &sent, wait.min(left))
            .await
            .map_err(|e| CallError::Dds {
                service: service.to_owned(),
                reason: format!("reading the answer: {e:?}"),
            })?;
        match answer {
            Some(response) => return Ok(response),
            None => wait = (wait * 2).min(resend.longest),
        }
    }
}

/// How often [`answer_to_any`] looks for an answer (ros2-client's own wait takes only the
/// answer to one request id, and drops the others').
const ANSWER_POLL: Duration = Duration::from_millis(1);

/// The answer to any of the requests `ids` that arrives within `limit`, or `None`. Answers to
/// other requests are dropped, as ros2-client's `async_receive_response` drops them. Any copy
/// will do: a copy whose delivery took longer than the wait before the next one (a large
/// request on a loaded machine, whose fragments are repaired) is still answered, and the
/// answer is taken.
async fn answer_to_any<Req, Resp>(
    client: &Client<Req, Resp>,
    ids: &[RmwRequestId],
    limit: Duration,
) -> ros2_client::ReadResult<Option<Resp>>
where
    Req: Message + 'static,
    Resp: Message + 'static,
{
    let deadline = Instant::now() + limit;
    loop {
        while let Some((id, response)) = client.receive_response()? {
            if ids.contains(&id) {
                return Ok(Some(response));
            }
        }
        let now = Instant::now();
        if now >= deadline {
            return Ok(None);
        }
        smol::Timer::after(ANSWER_POLL.min(deadline - now)).await;
    }
}

/// Sends `response` to request `id` of `service` once the client's reply reader is matched
/// (at most [`crate::REPLY_MATCH_WAIT`] later: [`ServiceServer::wait_for_client_reader`]); a
/// reply that cannot be sent is logged, not returned: the node must go on serving, and the
/// client sends its request again.
pub async fn reply<Req, Resp>(
    server: &ServiceServer<Req, Resp>,
    service: &str,
    id: RmwRequestId,
    response: Resp,
) where
    Req: Message + 'static,
    Resp: Message + 'static,
{
    if !server.wait_for_client_reader(&id).await {
        tracing::info!(
            service,
            topic = server.reply_topic(),
            "the client's reply reader is not matched: replying all the same"
        );
    }
    if let Err(e) = server.async_send_response(id, response).await {
        tracing::warn!(service, error = ?e, "reply not sent (a matched client stopped acknowledging?): the client will have to ask again");
    }
}
