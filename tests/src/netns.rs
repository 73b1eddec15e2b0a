//! The guard every DDS test starts with: refuse to run unless this process is inside a network
//! namespace that holds only a working loopback interface (`scripts/in-netns.sh`, i.e.
//! `unshare -n` + `ip link set lo up`), so no test can ever put DDS traffic on a real network.
//!
//! The check reads `/proc/self/net/dev`, which lists the interfaces of the *calling process'*
//! namespace. (`/sys/class/net` is no good: sysfs keeps showing the namespace that mounted it,
//! so inside `unshare -n` it still lists the host's eth0.)

use std::net::UdpSocket;
use std::time::Duration;

/// Why the environment is not a loopback-only namespace.
#[derive(Debug, thiserror::Error)]
pub enum NetnsError {
    /// Some interface other than `lo` exists here.
    #[error(
        "refusing to run a DDS test: network interfaces {interfaces:?} are present besides lo. \
         Run the tests inside a loopback-only namespace: scripts/in-netns.sh cargo test ..."
    )]
    NotIsolated {
        /// Non-loopback interface names.
        interfaces: Vec<String>,
    },
    /// `/proc/self/net/dev` could not be read.
    #[error("cannot read /proc/self/net/dev to check the network namespace: {reason}")]
    Unreadable {
        /// The I/O error.
        reason: String,
    },
    /// Only `lo` exists but a datagram to 127.0.0.1 does not come back (lo is down).
    #[error("loopback does not work in this namespace ({reason}); run `ip link set lo up` (scripts/in-netns.sh does)")]
    LoopbackDown {
        /// What failed.
        reason: String,
    },
}

/// Interface names listed in the text of `/proc/net/dev`.
pub fn interface_names(proc_net_dev: &str) -> Vec<String> {
    proc_net_dev
        .lines()
        .skip(2)
        .filter_map(|line| line.split_once(':').map(|(name, _)| name.trim().to_owned()))
        .filter(|name| !name.is_empty())
        .collect()
}

/// Ok when the only interface is a working `lo`; otherwise says what to do. Also arms the
/// binary's time limit ([`crate::watchdog::arm`]): every DDS test starts here.
pub fn require_loopback_netns() -> Result<(), NetnsError> {
    crate::watchdog::arm();
    let text =
        std::fs::read_to_string("/proc/self/net/dev").map_err(|e| NetnsError::Unreadable {
            reason: e.to_string(),
        })?;
    let others: Vec<String> = interface_names(&text)
        .into_iter()
        .filter(|n| n != "lo")
        .collect();
    if !others.is_empty() {
        return Err(NetnsError::NotIsolated { interfaces: others });
    }
    loopback_round_trip().map_err(|reason| NetnsError::LoopbackDown { reason })
}

fn loopback_round_trip() -> Result<(), String> {
    let socket = UdpSocket::bind("127.0.0.1:0").map_err(|e| format!("bind 127.0.0.1: {e}"))?;
    socket
        .set_read_timeout(Some(Duration::from_secs(2)))
        .map_err(|e| e.to_string())?;
    let me = socket.local_addr().map_err(|e| e.to_string())?;
    socket
        .send_to(b"netns-check", me)
        .map_err(|e| format!("send to {me}: {e}"))?;
    let mut buf = [0u8; 32];
    let (n, _) = socket
        .recv_from(&mut buf)
        .map_err(|e| format!("receive on {me}: {e}"))?;
    if &buf[..n] == b"netns-check" {
        Ok(())
    } else {
        Err("loopback returned different bytes".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interface_names_are_read_from_proc_net_dev() {
        let text = "Inter-|   Receive |  Transmit\n face |bytes packets|bytes\n    lo:    3193  0 0\n  eth0: 1926 0 0\n";
        assert_eq!(interface_names(text), ["lo", "eth0"]);
        let only_lo = "h1\nh2\n    lo:       0       0    0\n";
        assert_eq!(interface_names(only_lo), ["lo"]);
    }
}
