//! REP-2016 type hashes equal to what the rosidl generator writes: every message type of the
//! topic table and every type it refers to, against the `type_hashes` of the `*.json` type
//! descriptions that colcon's build of `msgs/` writes (snn_msgs, and tf2_msgs built beside it
//! from its definition) and that the Jazzy interface wheels ship (std_msgs, geometry_msgs,
//! sensor_msgs, nav_msgs, visualization_msgs, rosgraph_msgs, builtin_interfaces); and the
//! halves of the project's two services (`srv/*.json`). Needs `.venv` from
//! `scripts/python-env.sh` (it runs that colcon build), or the virtualenv `SNN_VENV` names
//! (as `scripts/rclpy-tests.sh` takes it): without it the test fails.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use snn_msgs::topics::{visit_topics, TableMessage, Topic, TopicVisitor};
use snn_msgs::{RosMessage, TypeInfo};

fn venv() -> PathBuf {
    let venv = std::env::var_os("SNN_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv"));
    assert!(
        venv.join("snn_msgs/install/snn_msgs").is_dir(),
        "{} has no colcon build of msgs/: run scripts/python-env.sh",
        venv.display()
    );
    venv
}

/// Every `(type_name, hash_string)` of the `*.json` files under `share`'s `<pkg>/msg/` and
/// `<pkg>/srv/`.
fn generated_hashes(share: &Path, out: &mut BTreeMap<String, String>) {
    let Ok(packages) = std::fs::read_dir(share) else {
        return;
    };
    let folders = packages
        .flatten()
        .flat_map(|p| ["msg", "srv"].map(|kind| p.path().join(kind)));
    for folder in folders {
        let Ok(files) = std::fs::read_dir(folder) else {
            continue;
        };
        for file in files.flatten() {
            let path = file.path();
            if path.extension().is_none_or(|e| e != "json") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let json: serde_json::Value = serde_json::from_str(&text).unwrap();
            for entry in json["type_hashes"].as_array().into_iter().flatten() {
                let name = entry["type_name"].as_str().unwrap().to_string();
                let hash = entry["hash_string"].as_str().unwrap().to_string();
                if let Some(seen) = out.insert(name.clone(), hash.clone()) {
                    assert_eq!(seen, hash, "{name}: two hashes in {}", path.display());
                }
            }
        }
    }
}

struct Types(Vec<TypeInfo>);
impl TopicVisitor for Types {
    type Error = ();
    fn visit<T: TableMessage>(&mut self, _topic: Topic<T>) -> Result<(), ()> {
        for info in std::iter::once(&T::INFO).chain(T::INFO.all_dependencies()) {
            if !self.0.iter().any(|t| t.ros_type() == info.ros_type()) {
                self.0.push(*info);
            }
        }
        Ok(())
    }
}

#[test]
fn type_hashes_equal_the_rosidl_generators() {
    let venv = venv();
    let mut generated = BTreeMap::new();
    generated_hashes(&venv.join("share"), &mut generated);
    for package in ["snn_msgs", "tf2_msgs"] {
        generated_hashes(
            &venv.join("snn_msgs/install").join(package).join("share"),
            &mut generated,
        );
    }
    let mut types = Types(Vec::new());
    visit_topics(&mut types).unwrap();
    // The services' halves, which no topic of the table carries as a message.
    types.0.extend([
        snn_msgs::SetGenomeRequest::INFO,
        snn_msgs::SetGenomeResponse::INFO,
        snn_msgs::StartTrialRequest::INFO,
        snn_msgs::StartTrialResponse::INFO,
    ]);
    assert!(types.0.len() >= 30, "{} types", types.0.len());
    for info in &types.0 {
        let name = info.ros_type();
        let want = generated
            .get(&name)
            .unwrap_or_else(|| panic!("{name}: no generated type description"));
        assert_eq!(
            &info.type_hash().unwrap(),
            want,
            "{name}: hashed text {}",
            info.hashed_description().unwrap()
        );
    }
    // The project's own, by name: a change to a .msg file changes them.
    assert!(generated.contains_key(snn_msgs::SensorFrame::ROS_TYPE));
}
