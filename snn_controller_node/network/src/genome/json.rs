//! Reading and writing the genome JSON format.
//!
//! Reading walks a `serde_json::Value` by hand, so that every error can name its
//! field as a path (`connections[3].to`), the value found and what was expected.

use serde::Serialize;
use serde_json::{Map, Value};

use super::{
    Connection, Genome, GenomeError, HiddenNeuron, NodeRef, Rates, SiteRule, SynapseType,
    GENOME_VERSION, MAX_GENOME_JSON_BYTES,
};

const TOP_FIELDS: &str = "version, synapse, hidden, connections, rates";
const HIDDEN_FIELDS: &str = "excitatory";
const CONNECTION_FIELDS: &str = "from, to, weight";
const RATE_FIELDS: &str = "mu, tau, omega, psi";

pub(super) fn from_json(text: &str, sites: SiteRule) -> Result<Genome, GenomeError> {
    if text.len() > MAX_GENOME_JSON_BYTES {
        return Err(GenomeError::TooLarge {
            bytes: text.len(),
            max: MAX_GENOME_JSON_BYTES,
        });
    }
    let value: Value = serde_json::from_str(text).map_err(|e| GenomeError::Json {
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    from_value(&value, sites)
}

pub(super) fn from_value(value: &Value, sites: SiteRule) -> Result<Genome, GenomeError> {
    let top = object(
        value,
        "(document)",
        "a JSON object with fields version, synapse, hidden, connections, rates",
    )?;
    only_fields(top, "", TOP_FIELDS)?;

    let version = required(top, "", "version", "1")?;
    if version.as_u64() != Some(GENOME_VERSION) {
        return Err(invalid(
            "version",
            version,
            "1 (the only genome format version)",
        ));
    }

    let synapse = required(
        top,
        "",
        "synapse",
        "\"unipolar\", \"bipolar\" or \"constant\"",
    )?;
    let synapse = synapse
        .as_str()
        .and_then(|s| s.parse::<SynapseType>().ok())
        .ok_or_else(|| {
            invalid(
                "synapse",
                synapse,
                "\"unipolar\", \"bipolar\" or \"constant\"",
            )
        })?;

    let hidden_value = required(top, "", "hidden", "an array of {\"excitatory\": bool}")?;
    let hidden = array(hidden_value, "hidden", "an array of {\"excitatory\": bool}")?
        .iter()
        .enumerate()
        .map(|(k, v)| hidden_neuron(v, &format!("hidden[{k}]")))
        .collect::<Result<Vec<_>, _>>()?;

    let conn_value = required(
        top,
        "",
        "connections",
        "an array of {\"from\", \"to\", \"weight\"}",
    )?;
    let connections = array(
        conn_value,
        "connections",
        "an array of {\"from\", \"to\", \"weight\"}",
    )?
    .iter()
    .enumerate()
    .map(|(k, v)| connection(v, &format!("connections[{k}]")))
    .collect::<Result<Vec<_>, _>>()?;

    let rates_value = required(
        top,
        "",
        "rates",
        "an object {\"mu\", \"tau\", \"omega\", \"psi\"}",
    )?;
    let rates = rates(rates_value)?;

    let genome = Genome {
        synapse,
        hidden,
        connections,
        rates,
    };
    genome.validate(sites)?;
    Ok(genome)
}

fn hidden_neuron(v: &Value, path: &str) -> Result<HiddenNeuron, GenomeError> {
    let obj = object(v, path, "an object {\"excitatory\": bool}")?;
    only_fields(obj, path, HIDDEN_FIELDS)?;
    let e = required(obj, path, "excitatory", "true or false")?;
    let excitatory = e
        .as_bool()
        .ok_or_else(|| invalid(&format!("{path}.excitatory"), e, "true or false"))?;
    Ok(HiddenNeuron { excitatory })
}

fn connection(v: &Value, path: &str) -> Result<Connection, GenomeError> {
    let obj = object(v, path, "an object {\"from\", \"to\", \"weight\"}")?;
    only_fields(obj, path, CONNECTION_FIELDS)?;
    let node = |name: &str| -> Result<NodeRef, GenomeError> {
        let field = format!("{path}.{name}");
        let v = required(
            obj,
            path,
            name,
            "a node reference such as \"i0\", \"h3\" or \"o1\"",
        )?;
        v.as_str()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| invalid(&field, v, "a node reference i0..i5, h<position> or o0..o1"))
    };
    let from = node("from")?;
    let to = node("to")?;
    let weight = number(obj, path, "weight")?;
    Ok(Connection { from, to, weight })
}

fn rates(v: &Value) -> Result<Rates, GenomeError> {
    let obj = object(
        v,
        "rates",
        "an object {\"mu\", \"tau\", \"omega\", \"psi\"}",
    )?;
    only_fields(obj, "rates", RATE_FIELDS)?;
    Ok(Rates {
        mu: number(obj, "rates", "mu")?,
        tau: number(obj, "rates", "tau")?,
        omega: number(obj, "rates", "omega")?,
        psi: number(obj, "rates", "psi")?,
    })
}

fn join(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.to_owned()
    } else {
        format!("{path}.{name}")
    }
}

fn invalid(field: &str, value: &Value, expected: &'static str) -> GenomeError {
    let mut shown = value.to_string();
    if shown.len() > 80 {
        let cut = (0..=80)
            .rev()
            .find(|&i| shown.is_char_boundary(i))
            .unwrap_or(0);
        shown.truncate(cut);
        shown.push('…');
    }
    GenomeError::Invalid {
        field: field.to_owned(),
        value: shown,
        expected,
    }
}

fn object<'a>(
    v: &'a Value,
    path: &str,
    expected: &'static str,
) -> Result<&'a Map<String, Value>, GenomeError> {
    v.as_object().ok_or_else(|| invalid(path, v, expected))
}

fn array<'a>(
    v: &'a Value,
    path: &str,
    expected: &'static str,
) -> Result<&'a Vec<Value>, GenomeError> {
    v.as_array().ok_or_else(|| invalid(path, v, expected))
}

fn only_fields(
    obj: &Map<String, Value>,
    path: &str,
    allowed: &'static str,
) -> Result<(), GenomeError> {
    match obj
        .keys()
        .find(|k| !allowed.split(", ").any(|a| a == k.as_str()))
    {
        Some(k) => Err(GenomeError::UnknownField {
            field: join(path, k),
            expected: allowed,
        }),
        None => Ok(()),
    }
}

fn required<'a>(
    obj: &'a Map<String, Value>,
    path: &str,
    name: &str,
    expected: &'static str,
) -> Result<&'a Value, GenomeError> {
    obj.get(name).ok_or_else(|| GenomeError::MissingField {
        field: join(path, name),
        expected,
    })
}

fn number(obj: &Map<String, Value>, path: &str, name: &str) -> Result<f64, GenomeError> {
    let v = required(obj, path, name, "a number in [0, 1]")?;
    v.as_f64()
        .ok_or_else(|| invalid(&join(path, name), v, "a number in [0, 1]"))
}

/// The serialized shape of a genome (version first, canonical connection order).
#[derive(Serialize)]
pub(super) struct GenomeOut<'a> {
    version: u64,
    synapse: SynapseType,
    hidden: &'a [HiddenNeuron],
    connections: Vec<Connection>,
    rates: Rates,
}

impl<'a> GenomeOut<'a> {
    pub(super) fn new(g: &'a Genome) -> Self {
        let mut connections = g.connections.clone();
        super::sort_canonical(&mut connections, g.hidden.len());
        GenomeOut {
            version: GENOME_VERSION,
            synapse: g.synapse,
            hidden: &g.hidden,
            connections,
            rates: g.rates,
        }
    }
}

pub(super) fn to_json(g: &Genome) -> String {
    // Serializing plain structs of strings, bools and f64 into a String cannot fail,
    // except for non-finite floats, which serde_json writes as null; validate() refuses them.
    serde_json::to_string_pretty(&GenomeOut::new(g)).unwrap_or_default()
}
