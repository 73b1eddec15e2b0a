//! Node references and connection sites (MODEL.md §1).
//!
//! A site is an ordered pair (from, to) of neurons that may hold a connection:
//! input→hidden (6·H), hidden→hidden without self-connections (H·(H−1)) and
//! hidden→output (2·H); under the reading `sites=io` ([`SiteRule::Io`]) also
//! input→output (6·2 = 12). Nothing else is legal: nothing into an input, nothing out
//! of an output, and no input→output under MODEL.md's `sites=no-io`.
//!
//! The canonical order puts the input→output sites last, after the three blocks of
//! MODEL.md, so every other site has the same index under both rules and a genome
//! without input→output connections sorts the same.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::GenomeError;

snn_msgs::reading_choice! {
    /// §1: which ordered pairs of neurons are connection sites (the reading `sites`).
    SiteRule {
        /// MODEL.md: input→hidden, hidden→hidden (not to itself), hidden→output.
        NoIo = "no-io",
        /// Those and the 12 input→output sites (the paper's "each possible connection
        /// site").
        Io = "io",
    }
}

/// Number of input neurons (MODEL.md §1).
pub const INPUTS: usize = 6;
/// Number of output neurons (MODEL.md §1).
pub const OUTPUTS: usize = 2;

/// A neuron of the network, by layer and index.
///
/// Written as `i0`–`i5`, `h0`–`h{H−1}` (hidden position order) and `o0`, `o1`.
///
/// ```
/// use snn_network::genome::NodeRef;
/// let r: NodeRef = "h3".parse().unwrap();
/// assert_eq!(r, NodeRef::Hidden(3));
/// assert_eq!(r.to_string(), "h3");
/// assert!("h03".parse::<NodeRef>().is_err()); // one spelling per neuron
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum NodeRef {
    /// Input neuron 0..=5 (MODEL.md §1 order: light 0, 2, 5, IR 0, 2, 5).
    Input(u8),
    /// Hidden neuron by position 0..H−1.
    Hidden(u16),
    /// Output neuron 0 or 1.
    Output(u8),
}

/// Why a node reference string could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{text}` is not a node reference: expected i0..i5, h<position> or o0..o1")]
pub struct NodeRefParseError {
    /// The text that was given.
    pub text: String,
}

impl fmt::Display for NodeRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NodeRef::Input(k) => write!(f, "i{k}"),
            NodeRef::Hidden(k) => write!(f, "h{k}"),
            NodeRef::Output(k) => write!(f, "o{k}"),
        }
    }
}

impl FromStr for NodeRef {
    type Err = NodeRefParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || NodeRefParseError { text: s.to_owned() };
        let mut chars = s.chars();
        let layer = chars.next().ok_or_else(err)?;
        let digits = chars.as_str();
        // Plain decimal, no sign, no leading zeros: each neuron has one spelling.
        let canonical = !digits.is_empty()
            && digits.bytes().all(|b| b.is_ascii_digit())
            && (digits == "0" || !digits.starts_with('0'));
        if !canonical {
            return Err(err());
        }
        let index: u16 = digits.parse().map_err(|_| err())?;
        match layer {
            'i' if (index as usize) < INPUTS => Ok(NodeRef::Input(index as u8)),
            'h' => Ok(NodeRef::Hidden(index)),
            'o' if (index as usize) < OUTPUTS => Ok(NodeRef::Output(index as u8)),
            _ => Err(err()),
        }
    }
}

impl From<NodeRef> for String {
    fn from(r: NodeRef) -> String {
        r.to_string()
    }
}

impl TryFrom<String> for NodeRef {
    type Error = NodeRefParseError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

/// Every legal site for `hidden` hidden neurons under `rule`, in canonical order:
/// input→hidden (input-major), hidden→hidden without self (from-major),
/// hidden→output (hidden-major), then under [`SiteRule::Io`] input→output
/// (input-major). MODEL.md §1.
///
/// ```
/// use snn_network::genome::{sites, site_count, NodeRef::*, SiteRule};
/// let all: Vec<_> = sites(2, SiteRule::NoIo).collect();
/// assert_eq!(all.len(), site_count(2, SiteRule::NoIo));
/// assert_eq!(all[0], (Input(0), Hidden(0)));
/// assert_eq!(all[12], (Hidden(0), Hidden(1)));
/// assert_eq!(all[17], (Hidden(1), Output(1)));
/// let io: Vec<_> = sites(2, SiteRule::Io).collect();
/// assert_eq!(io[..18], all[..]);
/// assert_eq!((io.len(), io[18], io[29]), (30, (Input(0), Output(0)), (Input(5), Output(1))));
/// ```
pub fn sites(hidden: usize, rule: SiteRule) -> impl Iterator<Item = (NodeRef, NodeRef)> {
    let h = hidden.min(u16::MAX as usize + 1) as u32;
    let input_hidden = (0..INPUTS as u8)
        .flat_map(move |i| (0..h).map(move |j| (NodeRef::Input(i), NodeRef::Hidden(j as u16))));
    let hidden_hidden = (0..h).flat_map(move |a| {
        (0..h)
            .filter(move |&b| b != a)
            .map(move |b| (NodeRef::Hidden(a as u16), NodeRef::Hidden(b as u16)))
    });
    let hidden_output = (0..h).flat_map(move |a| {
        (0..OUTPUTS as u8).map(move |o| (NodeRef::Hidden(a as u16), NodeRef::Output(o)))
    });
    let io_inputs = if rule == SiteRule::Io {
        INPUTS as u8
    } else {
        0
    };
    let input_output = (0..io_inputs)
        .flat_map(|i| (0..OUTPUTS as u8).map(move |o| (NodeRef::Input(i), NodeRef::Output(o))));
    input_hidden
        .chain(hidden_hidden)
        .chain(hidden_output)
        .chain(input_output)
}

/// Number of legal sites for `hidden` hidden neurons: 6H + H(H−1) + 2H, and 12 more
/// under [`SiteRule::Io`].
pub fn site_count(hidden: usize, rule: SiteRule) -> usize {
    let io = match rule {
        SiteRule::NoIo => 0,
        SiteRule::Io => INPUTS * OUTPUTS,
    };
    INPUTS * hidden + hidden * hidden.saturating_sub(1) + OUTPUTS * hidden + io
}

/// Whether `from → to` is a legal connection site for `hidden` hidden neurons under
/// `rule` (MODEL.md §1).
pub fn is_legal_site(from: NodeRef, to: NodeRef, hidden: usize, rule: SiteRule) -> bool {
    site_index(from, to, hidden, rule).is_some()
}

/// Position of the site `from → to` in the canonical order of [`sites`] under `rule`, or
/// `None` if the site is not legal. A site legal under both rules has the same index.
pub fn site_index(from: NodeRef, to: NodeRef, hidden: usize, rule: SiteRule) -> Option<usize> {
    let h = hidden;
    match (from, to) {
        (NodeRef::Input(i), NodeRef::Hidden(j)) if (i as usize) < INPUTS && (j as usize) < h => {
            Some(i as usize * h + j as usize)
        }
        (NodeRef::Hidden(a), NodeRef::Hidden(b))
            if a != b && (a as usize) < h && (b as usize) < h =>
        {
            let (a, b) = (a as usize, b as usize);
            let column = if b > a { b - 1 } else { b };
            Some(INPUTS * h + a * (h - 1) + column)
        }
        (NodeRef::Hidden(a), NodeRef::Output(o)) if (a as usize) < h && (o as usize) < OUTPUTS => {
            Some(INPUTS * h + h * (h - 1) + a as usize * OUTPUTS + o as usize)
        }
        (NodeRef::Input(i), NodeRef::Output(o))
            if rule == SiteRule::Io && (i as usize) < INPUTS && (o as usize) < OUTPUTS =>
        {
            Some(site_count(h, SiteRule::NoIo) + i as usize * OUTPUTS + o as usize)
        }
        _ => None,
    }
}

/// Why `from → to` is not a legal site under `rule`, for error messages; `None` if it is
/// legal.
pub(crate) fn site_problem(
    from: NodeRef,
    to: NodeRef,
    hidden: usize,
    rule: SiteRule,
) -> Option<&'static str> {
    match (from, to) {
        _ if is_legal_site(from, to, hidden, rule) => None,
        (_, NodeRef::Input(_)) => Some("nothing connects into an input neuron"),
        (NodeRef::Output(_), _) => Some("output neurons send nothing"),
        (NodeRef::Input(_), NodeRef::Output(_)) => Some(
            "there are no input→output sites under the reading sites=no-io (MODEL.md's); sites=io adds them",
        ),
        (NodeRef::Hidden(a), NodeRef::Hidden(b)) if a == b => {
            Some("a hidden neuron cannot connect to itself")
        }
        _ => Some("not a site of §1"),
    }
}

/// Checks that a reference names an existing neuron; `field` names it in the error.
pub(crate) fn check_ref(
    r: NodeRef,
    hidden: usize,
    field: impl Fn() -> String,
) -> Result<(), GenomeError> {
    let ok = match r {
        NodeRef::Input(k) => (k as usize) < INPUTS,
        NodeRef::Hidden(k) => (k as usize) < hidden,
        NodeRef::Output(k) => (k as usize) < OUTPUTS,
    };
    if ok {
        Ok(())
    } else {
        Err(GenomeError::NodeOutOfRange {
            field: field(),
            value: r.to_string(),
            hidden,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use snn_msgs::reading::Choice;

    /// §1: the canonical order and `site_index` agree under both rules, the count is
    /// 6H + H(H−1) + 2H (+ 12 under `sites=io`), and a site legal under both rules has
    /// the same index under both.
    #[test]
    fn section1_site_order_matches_site_index() {
        for h in 1..6 {
            for rule in SiteRule::ALL.iter().copied() {
                let all: Vec<_> = sites(h, rule).collect();
                assert_eq!(all.len(), site_count(h, rule));
                for (k, &(from, to)) in all.iter().enumerate() {
                    assert_eq!(site_index(from, to, h, rule), Some(k), "{from}->{to} h={h}");
                    if rule == SiteRule::Io && k < site_count(h, SiteRule::NoIo) {
                        assert_eq!(site_index(from, to, h, SiteRule::NoIo), Some(k));
                    }
                }
            }
        }
        assert_eq!(site_count(9, SiteRule::NoIo), 54 + 72 + 18);
        assert_eq!(site_count(9, SiteRule::Io), 54 + 72 + 18 + 12);
    }

    /// §1: sites that are not legal.
    #[test]
    fn section1_illegal_sites() {
        use NodeRef::*;
        for rule in SiteRule::ALL.iter().copied() {
            assert!(!is_legal_site(Hidden(2), Hidden(2), 9, rule));
            assert!(!is_legal_site(Output(0), Hidden(1), 9, rule));
            assert!(!is_legal_site(Output(0), Output(1), 9, rule));
            assert!(!is_legal_site(Hidden(0), Input(1), 9, rule));
            assert!(!is_legal_site(Input(0), Input(1), 9, rule));
            assert!(!is_legal_site(Input(0), Hidden(9), 9, rule));
            assert!(is_legal_site(Hidden(8), Hidden(0), 9, rule));
        }
        assert!(!is_legal_site(Input(0), Output(1), 9, SiteRule::NoIo));
        assert!(is_legal_site(Input(0), Output(1), 9, SiteRule::Io));
        assert!(is_legal_site(Input(5), Output(0), 1, SiteRule::Io));
    }

    #[test]
    fn node_ref_parsing() {
        assert_eq!("i5".parse(), Ok(NodeRef::Input(5)));
        assert_eq!("o1".parse(), Ok(NodeRef::Output(1)));
        assert_eq!("h0".parse(), Ok(NodeRef::Hidden(0)));
        assert_eq!("h65535".parse(), Ok(NodeRef::Hidden(65535)));
        for bad in [
            "", "i", "i6", "o2", "h+1", "h-1", "h01", "x1", "h65536", "H1", "h 1", "h1 ",
        ] {
            assert!(bad.parse::<NodeRef>().is_err(), "{bad:?}");
        }
    }
}
