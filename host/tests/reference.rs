//! The scene reference (`talus case --reference`): the README's copy is the one the scene types
//! generate, and every key the canonical cases and the shipped scenes use is in it.

use std::path::Path;
use talus_host::commands::case::reference;

const START: &str = "<!-- talus case --reference: start -->\n";
const END: &str = "<!-- talus case --reference: end -->";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the repository root")
}

#[test]
fn the_readme_holds_the_current_reference() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let (_, rest) = readme.split_once(START).expect("the start marker");
    let (copy, _) = rest.split_once(END).expect("the end marker");
    assert!(
        copy == reference(),
        "README.md's scene reference is out of date: replace the text between the markers \
         with the output of `cargo run --release -p talus-host -- case --reference`"
    );
}

/// Every key of a TOML table, with its table path (`terrain.bbox`), tables of tables and arrays
/// of tables walked.
fn keys(prefix: &str, table: &toml::Table, out: &mut Vec<(String, String)>) {
    for (k, v) in table {
        match v {
            toml::Value::Table(t) => {
                out.push((prefix.to_string(), k.clone()));
                keys(&format!("{prefix}{k}."), t, out);
            }
            toml::Value::Array(a) if a.iter().all(toml::Value::is_table) && !a.is_empty() => {
                out.push((prefix.to_string(), k.clone()));
                for t in a.iter().filter_map(toml::Value::as_table) {
                    keys(&format!("{prefix}{k}."), t, out);
                }
            }
            _ => out.push((prefix.to_string(), k.clone())),
        }
    }
}

#[test]
fn every_key_the_shipped_scenes_use_is_in_the_reference() {
    let text = reference();
    let mut scenes: Vec<(String, String)> = talus_host::scene::cases::CASES
        .iter()
        .map(|c| (c.name.to_string(), c.toml.to_string()))
        .collect();
    for e in std::fs::read_dir(root().join("host/scenes")).expect("host/scenes") {
        let p = e.expect("entry").path();
        if p.extension().is_some_and(|x| x == "toml") {
            let t = std::fs::read_to_string(&p).expect("a scene");
            scenes.push((p.display().to_string(), t));
        }
    }
    assert!(scenes.len() > 10, "{} scenes", scenes.len());
    let mut checked = 0;
    for (name, toml_text) in scenes {
        let table: toml::Table = toml::from_str(&toml_text).expect("TOML");
        let mut all = Vec::new();
        keys("", &table, &mut all);
        for (prefix, key) in all {
            let row = format!("| `{key}` |");
            let section = format!("`[{prefix}{key}]`");
            let array = format!("`[[{prefix}{key}]]`");
            // A tag (kind, shape) is stated with its values, not as a row; the key of an
            // inline table in its value's type.
            let tag = format!("`{key}` is one of");
            let inline = format!("{{ {key} =");
            assert!(
                text.contains(&row)
                    || text.contains(&section)
                    || text.contains(&array)
                    || text.contains(&tag)
                    || text.contains(&inline),
                "{name}: key {prefix}{key} is not in the reference"
            );
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked} keys checked");
}
