//! CDR encoding of messages as rosbag2 stores them: a 4-byte encapsulation header
//! (`00 01 00 00`, little-endian CDR) then the body, alignment counted from the end of the
//! header. `cdr-encoding` (what rustdds uses) writes only the body; DDS adds the header itself.

use byteorder::{BigEndian, LittleEndian};

use crate::error::MsgError;
use crate::message::RosMessage;

/// Encapsulation header of little-endian plain CDR, as rosbag2 and DDS write it.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// CDR body (little-endian, no header) of `msg`.
pub fn to_cdr_body<T: RosMessage>(msg: &T) -> Result<Vec<u8>, MsgError> {
    cdr_encoding::to_vec::<T, LittleEndian>(msg).map_err(|source| MsgError::Serialize {
        ros_type: T::ROS_TYPE,
        source,
    })
}

/// Header plus little-endian CDR body of `msg`: a rosbag2 message payload.
///
/// ```
/// use snn_msgs::{cdr, Time, Clock};
/// let bytes = cdr::to_cdr(&Clock { clock: Time { sec: 1, nanosec: 2 } }).unwrap();
/// assert_eq!(bytes, [0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0]);
/// assert_eq!(cdr::from_cdr::<Clock>(&bytes).unwrap().clock.nanosec, 2);
/// ```
pub fn to_cdr<T: RosMessage>(msg: &T) -> Result<Vec<u8>, MsgError> {
    let body = to_cdr_body(msg)?;
    let mut out = Vec::with_capacity(CDR_LE_HEADER.len() + body.len());
    out.extend_from_slice(&CDR_LE_HEADER);
    out.extend_from_slice(&body);
    Ok(out)
}

/// Decodes a little-endian CDR body (no header); the whole body must be used, apart from at
/// most 3 bytes of padding.
pub fn from_cdr_body<T: RosMessage>(body: &[u8]) -> Result<T, MsgError> {
    decode::<T, LittleEndian>(body)
}

/// Decodes a payload with its encapsulation header (CDR_LE or CDR_BE).
pub fn from_cdr<T: RosMessage>(bytes: &[u8]) -> Result<T, MsgError> {
    if bytes.len() < 4 {
        return Err(MsgError::MissingHeader {
            ros_type: T::ROS_TYPE,
            len: bytes.len(),
        });
    }
    let body = &bytes[4..];
    match [bytes[0], bytes[1]] {
        [0x00, 0x01] => decode::<T, LittleEndian>(body),
        [0x00, 0x00] => decode::<T, BigEndian>(body),
        id => Err(MsgError::UnknownEncapsulation {
            ros_type: T::ROS_TYPE,
            id,
        }),
    }
}

fn decode<T: RosMessage, BO: byteorder::ByteOrder>(body: &[u8]) -> Result<T, MsgError> {
    let (msg, used) =
        cdr_encoding::from_bytes::<T, BO>(body).map_err(|source| MsgError::Deserialize {
            ros_type: T::ROS_TYPE,
            len: body.len(),
            source,
        })?;
    let extra = body.len().saturating_sub(used);
    if extra > 3 {
        return Err(MsgError::TrailingBytes {
            ros_type: T::ROS_TYPE,
            extra,
        });
    }
    Ok(msg)
}
