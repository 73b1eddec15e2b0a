//! Message-by-message comparison of two recordings, keyed by (log time, topic), naming the
//! first differing field as a JSON path (`odom.pose.pose.position.x`).

use std::collections::BTreeMap;
use std::fmt;

use serde_json::Value;
use snn_msgs::AnyMessage;

/// The first difference between a bag and a re-run.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// Relative topic name.
    pub topic: String,
    /// Log time, ns.
    pub log_time: u64,
    /// Field path inside the message (`""` when a whole message is missing).
    pub field: String,
    /// The bag's value (`"missing"` when the bag lacks the message).
    pub recorded: String,
    /// The re-run's value (`"missing"` when the re-run lacks it).
    pub replayed: String,
}

impl fmt::Display for Difference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let field = if self.field.is_empty() {
            String::new()
        } else {
            format!(" field {}", self.field)
        };
        write!(
            f,
            "topic {}{field} (log time {} ns): bag {} vs replay {}",
            self.topic, self.log_time, self.recorded, self.replayed
        )
    }
}

/// A message as JSON (field names as in the .msg files).
pub fn to_json(m: &AnyMessage) -> Value {
    let v = match m {
        AnyMessage::Range(x) => serde_json::to_value(x),
        AnyMessage::Illuminance(x) => serde_json::to_value(x),
        AnyMessage::SensorFrame(x) => serde_json::to_value(x),
        AnyMessage::Bumper(x) => serde_json::to_value(x),
        AnyMessage::Twist(x) => serde_json::to_value(x),
        AnyMessage::WheelCommand(x) => serde_json::to_value(x),
        AnyMessage::Odometry(x) => serde_json::to_value(x),
        AnyMessage::Clock(x) => serde_json::to_value(x),
        AnyMessage::TrialStatus(x) => serde_json::to_value(x),
        AnyMessage::NetworkActivity(x) => serde_json::to_value(x),
        other => Ok(Value::String(format!("{other:?}"))),
    };
    v.unwrap_or(Value::Null)
}

fn first_field(path: &str, a: &Value, b: &Value) -> Option<(String, String, String)> {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, va) in x {
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                match y.get(k) {
                    Some(vb) => {
                        if let Some(d) = first_field(&sub, va, vb) {
                            return Some(d);
                        }
                    }
                    None => return Some((sub, va.to_string(), "missing".into())),
                }
            }
            None
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (va, vb))| first_field(&format!("{path}[{i}]"), va, vb)),
        _ if a == b => None,
        _ => Some((path.to_string(), a.to_string(), b.to_string())),
    }
}

/// The first difference between `recorded` and `replayed`, in (log time, topic) order;
/// `None` when both hold the same messages. Returns the log time with it.
pub fn first_difference(
    recorded: &[(String, u64, AnyMessage)],
    replayed: &[(String, u64, AnyMessage)],
) -> Option<(u64, Difference)> {
    let key = |v: &[(String, u64, AnyMessage)]| -> BTreeMap<(u64, String), AnyMessage> {
        v.iter()
            .map(|(t, l, m)| ((*l, t.clone()), m.clone()))
            .collect()
    };
    let (a, b) = (key(recorded), key(replayed));
    let mut keys: Vec<&(u64, String)> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    for k in keys {
        let (l, topic) = (k.0, k.1.clone());
        let diff = |field: String, recorded: String, replayed: String| {
            Some((
                l,
                Difference {
                    topic: topic.clone(),
                    log_time: l,
                    field,
                    recorded,
                    replayed,
                },
            ))
        };
        match (a.get(k), b.get(k)) {
            (Some(x), Some(y)) if x == y => {}
            (Some(x), Some(y)) => {
                let (field, r, p) = first_field("", &to_json(x), &to_json(y)).unwrap_or_default();
                return diff(field, r, p);
            }
            (Some(_), None) => return diff(String::new(), "present".into(), "missing".into()),
            (None, Some(_)) => return diff(String::new(), "missing".into(), "present".into()),
            (None, None) => {}
        }
    }
    None
}
