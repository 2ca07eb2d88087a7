#!/usr/bin/env bash
# Every test of gravpy. CI (.ci/run) calls exactly this script; the README names it.
# It installs what the tests need from the project's own files, so it passes on a clean clone.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

step() { printf '\n==> %s\n' "$*"; }

step "install gravpy and its test dependencies"
python3 -m pip install --quiet --disable-pip-version-check ".[test]"

step "cargo fmt --check"
cargo fmt --all --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "cargo test (release: the physics tests run full-size integrals)"
cargo test --workspace --release

step "cargo bench --no-run"
cargo bench --workspace --no-run

step "cargo doc (no warnings; the crate-level example runs as a doctest in cargo test)"
RUSTDOCFLAGS=-Dwarnings cargo doc --no-deps --workspace

step "examples/embed_table2: gravkernel in a plain Rust binary"
cargo run --quiet --release -p gravkernel --example embed_table2 > /dev/null

step "mypy and stubtest"
python3 -m mypy
python3 -m mypy.stubtest gravpy._gravpy

step "docs: generated files up to date, and the tutorial runs"
python3 scripts/gen_docs.py --check
tutorial_out="$(mktemp -d)"
python3 docs/tutorial.py --out "$tutorial_out"
rm -rf "$tutorial_out"

step "fuzz smoke run (the long runs are in the closing notes; findings become regression tests)"
# cargo fuzz needs nightly-only compiler flags; RUSTC_BOOTSTRAP lets the stable toolchain,
# the only one this project's machines have, accept them for the fuzz build alone.
command -v cargo-fuzz >/dev/null || cargo install --quiet --locked cargo-fuzz
fuzz_corpus="$(mktemp -d)"
cp fuzz/seeds/setup_file/* "$fuzz_corpus"/
(cd fuzz && RUSTC_BOOTSTRAP=1 cargo fuzz run -O setup_file "$fuzz_corpus" -- -runs=20000 \
  && RUSTC_BOOTSTRAP=1 cargo fuzz run -O geometry -- -runs=20000) > "$fuzz_corpus/log" 2>&1 \
  || { tail -n 40 "$fuzz_corpus/log"; exit 1; }
rm -rf "$fuzz_corpus"
echo "fuzz smoke: 20000 runs per target, no crash"

step "pytest"
# The package lives in python/, not at the root, so this tests the installed copy.
python3 -m pytest python_tests -q
