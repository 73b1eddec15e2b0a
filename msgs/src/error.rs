//! Errors of this crate.

/// What went wrong encoding or decoding a message.
#[derive(Debug, thiserror::Error)]
pub enum MsgError {
    /// The CDR serialiser refused the value.
    #[error("cannot serialise {ros_type} to CDR")]
    Serialize {
        /// ROS type being written.
        ros_type: &'static str,
        /// Serialiser error.
        #[source]
        source: cdr_encoding::Error,
    },
    /// The bytes are not a valid CDR body of this type.
    #[error("cannot deserialise {ros_type} from {len} bytes of CDR")]
    Deserialize {
        /// ROS type expected.
        ros_type: &'static str,
        /// Length of the body.
        len: usize,
        /// Deserialiser error.
        #[source]
        source: cdr_encoding::Error,
    },
    /// Fewer than 4 bytes: no room for the encapsulation header.
    #[error("CDR payload of {ros_type} has {len} bytes; expected at least the 4-byte encapsulation header")]
    MissingHeader {
        /// ROS type expected.
        ros_type: &'static str,
        /// Bytes present.
        len: usize,
    },
    /// The encapsulation header names an encoding other than plain CDR.
    #[error("CDR payload of {ros_type} has encapsulation {id:02x?}; expected [00, 01] (CDR_LE) or [00, 00] (CDR_BE)")]
    UnknownEncapsulation {
        /// ROS type expected.
        ros_type: &'static str,
        /// The two identifier bytes found.
        id: [u8; 2],
    },
    /// More bytes follow the message than the at most 3 of alignment padding.
    #[error("CDR payload of {ros_type} has {extra} bytes after the message; expected at most 3 bytes of padding")]
    TrailingBytes {
        /// ROS type expected.
        ros_type: &'static str,
        /// Bytes left over.
        extra: usize,
    },
}
