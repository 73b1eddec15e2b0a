//! The error type of this library: everything that can be wrong with a genome.

/// What is wrong with a genome (its JSON text or its contents).
///
/// Every variant names the offending field as a path into the JSON document
/// (e.g. `connections[3].to`), the value found, and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenomeError {
    /// The text is larger than [`super::MAX_GENOME_JSON_BYTES`]; it is refused before parsing.
    #[error("genome JSON is {bytes} bytes: expected at most {max} bytes")]
    TooLarge {
        /// Size of the text.
        bytes: usize,
        /// The limit.
        max: usize,
    },
    /// The text is not JSON.
    #[error("genome is not valid JSON at line {line}, column {column}: {message}")]
    Json {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde_json's description.
        message: String,
    },
    /// A required field is absent.
    #[error("{field}: missing: expected {expected}")]
    MissingField {
        /// Path of the missing field.
        field: String,
        /// What should be there.
        expected: &'static str,
    },
    /// A field this format does not have.
    #[error("{field}: unknown field: expected only {expected}")]
    UnknownField {
        /// Path of the unknown field.
        field: String,
        /// The fields allowed at this place.
        expected: &'static str,
    },
    /// A field has the wrong JSON type or an unsupported value.
    #[error("{field}: found {value}: expected {expected}")]
    Invalid {
        /// Path of the field.
        field: String,
        /// The value found (as JSON text).
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A node reference names a neuron that does not exist.
    #[error("{field}: `{value}` does not exist: expected i0..i5, h0..h{} or o0..o1", hidden.saturating_sub(1))]
    NodeOutOfRange {
        /// Path of the reference.
        field: String,
        /// The reference.
        value: String,
        /// Number of hidden neurons of the genome.
        hidden: usize,
    },
    /// A connection at a site MODEL.md §1 does not allow.
    #[error("{field}: {from}→{to} is not a connection site: {reason}; expected input→hidden, hidden→hidden (not to itself) or hidden→output")]
    IllegalSite {
        /// Path of the connection.
        field: String,
        /// Presynaptic neuron.
        from: String,
        /// Postsynaptic neuron.
        to: String,
        /// Why the site is illegal.
        reason: &'static str,
    },
    /// Two connections at the same site.
    #[error("{field}: {from}→{to} is already connected by connections[{first}]: expected each site at most once")]
    DuplicateSite {
        /// Path of the second connection.
        field: String,
        /// Presynaptic neuron.
        from: String,
        /// Postsynaptic neuron.
        to: String,
        /// Index of the first connection at this site.
        first: usize,
    },
    /// A weight or rate outside [0, 1] or not finite.
    #[error("{field}: {value} is out of range: expected a finite number in [0, 1]")]
    OutOfRange {
        /// Path of the number.
        field: String,
        /// The number.
        value: f64,
    },
    /// A genome needs at least one and at most [`super::MAX_HIDDEN`] hidden neurons.
    #[error("hidden: {count} hidden neurons: expected 1..={max}")]
    HiddenCount {
        /// Number given.
        count: usize,
        /// The limit.
        max: usize,
    },
}
