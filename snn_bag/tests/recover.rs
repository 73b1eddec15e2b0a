//! Recovery of cut MCAP files (`snn_bag::recover`): a bag of many small chunks is cut at
//! every kind of point (inside the header, inside a chunk, between records, inside the
//! summary) and recovered; what comes back is exactly the messages of the complete chunks
//! before the cut, readable by [`BagReader`], with a metadata.yaml that counts them. Folders
//! and files that are not bags are refused with an error naming them.

mod common;

use std::fs;
use std::path::Path;

use snn_bag::recover::{locate, salvage, write_recovered};
use snn_bag::{BagOptions, BagReader, BagWriter, ChunkCompression};
use snn_msgs::{topics, Clock, Time};

/// A finished bag of `n` clock messages in chunks of about 2 KiB, plus a metadata record
/// written first (as the trial recorder writes its header).
fn small_chunked_bag(dir: &Path, n: u64) -> Vec<(String, u64, Vec<u8>)> {
    let options = BagOptions {
        compression: ChunkCompression::Zstd,
        chunk_size: 2048,
        ..BagOptions::default()
    };
    let mut bag = BagWriter::create_with(dir, options).unwrap();
    let clock = bag.add_topic(&topics::CLOCK, "/").unwrap();
    bag.add_metadata("first", [("k".to_string(), "v".to_string())].into())
        .unwrap();
    bag.flush().unwrap();
    for i in 0..n {
        let t = i * 64_000_000;
        bag.write(
            &clock,
            t,
            &Clock {
                clock: Time::from_nanos(t),
            },
        )
        .unwrap();
    }
    let done = bag.finish().unwrap();
    messages(&done.dir)
}

fn messages(dir: &Path) -> Vec<(String, u64, Vec<u8>)> {
    BagReader::open(dir)
        .unwrap()
        .messages()
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.topic, m.log_time, m.data)
        })
        .collect()
}

#[test]
fn a_cut_file_comes_back_with_every_complete_chunk() {
    let tmp = tempfile::tempdir().unwrap();
    let full_dir = tmp.path().join("full");
    let all = small_chunked_bag(&full_dir, 3000);
    let bytes = fs::read(full_dir.join("full_0.mcap")).unwrap();
    let mut last_count = 0;
    let mut recovered_counts = Vec::new();
    // Every 997 bytes (a prime, so cuts land at all offsets inside records) and the end.
    let cuts: Vec<usize> = (100..bytes.len())
        .step_by(997)
        .chain([bytes.len()])
        .collect();
    for (i, &cut) in cuts.iter().enumerate() {
        let name = format!("cut{i}");
        let partial = tmp.path().join(format!("{name}.partial"));
        fs::create_dir(&partial).unwrap();
        fs::write(partial.join(format!("{name}_0.mcap")), &bytes[..cut]).unwrap();
        let at = locate(&tmp.path().join(&name)).unwrap();
        assert_eq!(at.dir, partial);
        let found = salvage(&at.mcap_path).unwrap();
        assert_eq!(
            found.intact(),
            cut == bytes.len(),
            "cut at {cut}: {:?}",
            found.stopped
        );
        assert!(found.kept_bytes <= cut as u64);
        if !found.messages.is_empty() {
            // Written before any message, so kept whenever a message is.
            assert_eq!(found.metadata("first").map(|m| m["k"].as_str()), Some("v"));
        }
        let report = write_recovered(&at, &found, Vec::new()).unwrap();
        assert_eq!(report.dir, tmp.path().join(&name), "renamed from .partial");
        assert!(!partial.exists());
        let got = messages(&report.dir);
        assert_eq!(got[..], all[..got.len()], "cut at {cut}: not a prefix");
        assert!(
            got.len() >= last_count,
            "a later cut recovers no fewer messages"
        );
        last_count = got.len();
        recovered_counts.push(got.len());
        assert_eq!(report.message_count, got.len() as u64);
        let yaml = fs::read_to_string(report.dir.join("metadata.yaml")).unwrap();
        assert!(
            yaml.contains(&format!("  message_count: {}\n", got.len())),
            "{yaml}"
        );
        if cut == bytes.len() {
            assert_eq!(report.original, None, "an intact file is left as it was");
            assert_eq!(got.len(), all.len());
        } else {
            let orig = report.original.clone().unwrap();
            assert_eq!(
                fs::read(orig).unwrap(),
                &bytes[..cut],
                "the damaged file is kept"
            );
        }
    }
    // Losing more than one chunk's worth (about 2 KiB: 100 messages) to a cut is a bug.
    for (cut, got) in cuts.iter().zip(&recovered_counts) {
        let lost = all.len() - got;
        let tail = bytes.len() - cut;
        assert!(
            lost <= 120 + tail / 10,
            "cut at {cut} ({tail} bytes before the end) lost {lost} messages"
        );
    }
    println!(
        "cuts: {} recovered counts: {recovered_counts:?}",
        cuts.len()
    );
}

#[test]
fn what_is_not_a_bag_is_refused_with_its_name() {
    let tmp = tempfile::tempdir().unwrap();
    let empty = tmp.path().join("empty");
    fs::create_dir(&empty).unwrap();
    let err = locate(&empty).unwrap_err().to_string();
    assert!(
        err.contains("no .mcap file") && err.contains("empty"),
        "{err}"
    );

    let junk = tmp.path().join("junk.mcap");
    fs::write(&junk, b"not an mcap file at all").unwrap();
    let at = locate(&junk).unwrap();
    let err = salvage(&at.mcap_path).unwrap_err().to_string();
    assert!(
        err.contains("junk.mcap") && err.contains("MCAP magic"),
        "{err}"
    );

    let missing = tmp.path().join("missing");
    let err = locate(&missing).unwrap_err().to_string();
    assert!(
        err.contains("missing") && err.contains("no such file"),
        "{err}"
    );

    // A recovered bag is not renamed over an existing one.
    small_chunked_bag(&tmp.path().join("taken"), 10);
    fs::create_dir(tmp.path().join("taken.partial")).unwrap();
    fs::write(tmp.path().join("taken.partial/taken_0.mcap"), b"").unwrap();
    let err = locate(&tmp.path().join("taken.partial"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("already exists"), "{err}");
}

/// A damaged length field must not make salvage allocate it: a record claiming 2^62 bytes
/// ends the salvage with an error message, not an allocation failure.
#[test]
fn a_huge_record_length_is_refused_before_allocating() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("b");
    small_chunked_bag(&dir, 10);
    let path = dir.join("b_0.mcap");
    let mut bytes = fs::read(&path).unwrap();
    // The first record after the magic is the header: opcode at 8, length at 9..17.
    bytes[9..17].copy_from_slice(&(1u64 << 62).to_le_bytes());
    fs::write(&path, &bytes).unwrap();
    let found = salvage(&path).unwrap();
    let why = found.stopped.unwrap();
    assert!(
        why.contains("byte 8") && why.contains("exceeds limit"),
        "{why}"
    );
    assert_eq!(found.messages.len(), 0);
}
