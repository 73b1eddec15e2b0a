"""The first call of a fresh Cyclone DDS client is answered (`--service-mapping cyclone`).

rmw_cyclonedds_cpp is not on the Python package registry (the Jazzy wheels ship rclpy with
rmw_fastrtps_cpp only), so the client here is the Cyclone DDS library itself (its Python
binding, the C library under rmw_cyclonedds) laid out as rmw_cyclonedds lays out a client: a
request writer on ``rq/<service>Request`` and a reply reader on ``rr/<service>Reply``, both
reliable, volatile, keep-last 10 (the services' default QoS), the request and reply prefixed
with rmw_cyclonedds' header (client id, sequence number); it waits until both endpoints have
matched the server, as ``rmw_service_server_is_available`` does, then sends its request once.

A volatile Cyclone reader takes nothing of a writer before the writer's first heartbeat, and
then only what comes after that heartbeat's last sequence number; before the fix the server's
reply often went out before such a heartbeat, and 1-4 of 40 fresh clients got no answer
(docs/model-notes/graph.md, "The Cyclone first reply").
"""

import pathlib
import sys
import time

from conftest import GENOMES, STARTUP_S

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "graph_python"))
import dds_peer  # noqa: E402  (sets CYCLONEDDS_URI: loopback only, no multicast)
from cyclonedds.core import Policy, Qos  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402

# Fresh clients, one first call each.
TRIES = 30
# How long a client waits for its answer (answers come within milliseconds; a loaded host).
ANSWER_S = 10.0

SERVICES_QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.Durability.Volatile,
    Policy.History.KeepLast(10),
)


def first_call(domain, try_index, genome):
    """One fresh client's first set_genome call: (answered, accepted, seconds to answer)."""
    dp = DomainParticipant(domain)
    requests = DataWriter(
        dp, Topic(dp, "rq/snn_controller/set_genomeRequest", dds_peer.SetGenomeRequest), qos=SERVICES_QOS
    )
    replies = DataReader(
        dp, Topic(dp, "rr/snn_controller/set_genomeReply", dds_peer.SetGenomeReply), qos=SERVICES_QOS
    )
    matched = dds_peer.wait_until(
        lambda: requests.get_publication_matched_status().current_count > 0
        and replies.get_subscription_matched_status().current_count > 0,
        time.monotonic() + STARTUP_S,
    )
    assert matched, f"client {try_index}: the server was not matched within {STARTUP_S} s"
    client_id = list((try_index + 1).to_bytes(8, "little"))
    requests.write(dds_peer.SetGenomeRequest(client_id, 0, 1, genome, "unipolar", "", "", False, 0))
    sent = time.monotonic()
    while time.monotonic() < sent + ANSWER_S:
        for reply in dds_peer.data(replies.take(N=16)):
            if list(reply.client_guid) == client_id and reply.sequence_low == 1:
                return True, bool(reply.accepted), time.monotonic() - sent
        time.sleep(0.002)
    return False, None, None


def test_the_first_call_of_every_fresh_cyclone_client_is_answered(domain, start_node):
    start_node("snn_controller_node", "run", "--service-mapping", "cyclone")
    genome = (GENOMES / "phototaxis-unipolar-solver.genome.json").read_text()
    outcomes = [first_call(domain, i, genome) for i in range(TRIES)]
    unanswered = [i for i, (answered, _, _) in enumerate(outcomes) if not answered]
    assert not unanswered, f"no answer to the first call of clients {unanswered} of {TRIES}"
    assert all(accepted for _, accepted, _ in outcomes), "a good genome was refused"
