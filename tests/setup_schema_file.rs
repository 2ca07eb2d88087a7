//! The Python package's copy of the setup file's JSON schema, `python/gravpy/setup_schema.json`,
//! is gravkernel's `setup_json_schema()` byte for byte. The package reads the file rather than
//! asking the extension, which then carries no schema generator (schemars and serde_json).
//!
//! After changing a spec struct (a key, its doc comment, unit or range), rewrite the file with
//!
//! ```text
//! GRAVPY_WRITE_SETUP_SCHEMA=1 cargo test --release -p gravkernel --test setup_schema_file
//! ```

use std::path::PathBuf;

fn schema_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../python/gravpy/setup_schema.json")
}

#[test]
fn the_python_package_ships_the_schema_gravkernel_generates() {
    let generated = gravkernel::setup_json_schema() + "\n";
    let path = schema_file();
    if std::env::var("GRAVPY_WRITE_SETUP_SCHEMA").as_deref() == Ok("1") {
        std::fs::write(&path, &generated).expect("python/gravpy/setup_schema.json is writable");
        return;
    }
    let shipped = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        shipped == generated,
        "{} is not gravkernel's setup_json_schema(): rewrite it with \
         GRAVPY_WRITE_SETUP_SCHEMA=1 cargo test --release -p gravkernel --test setup_schema_file",
        path.display()
    );
}
