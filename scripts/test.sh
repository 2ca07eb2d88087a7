#!/usr/bin/env bash
# Every test of gravpy. CI (.ci/run) calls exactly this script; the README names it.
#
# What it installs: into the Python that runs it (python3 on PATH; use a virtual environment
# if you do not want that), the gravpy wheel it builds and the test and docs requirements
# (pytest, pytest-xdist, hypothesis, mypy, matplotlib, dask, xarray, pandas, sphinx, myst-parser, numpydoc);
# under target/, the packaging tools (target/dist-tools) and a throw-away environment for the
# installed-wheel check (target/wheel-venv). Nothing is installed with cargo install, and no
# nightly compiler flag is used. Each stage prints its name and how long it took.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

started=$SECONDS
stage_started=$SECONDS
stage_name=""
stage() {
  if [ -n "$stage_name" ]; then
    printf '    (%s: %d s)\n' "$stage_name" $((SECONDS - stage_started))
  fi
  stage_name="$1"
  stage_started=$SECONDS
  printf '\n==> [%3d s] %s\n' $((SECONDS - started)) "$1"
}
trap 'printf "\n==> stopped in stage: %s\n" "$stage_name" >&2' ERR

dist="target/dist-out"
docs_out="target/docs-html"

stage "cargo fmt --check"
cargo fmt --all --check

stage "cargo clippy -D warnings (every target: library, tests, examples, benchmarks)"
cargo clippy --workspace --all-targets -- -D warnings

stage "cargo test --release (physics at full size, the fuzz corpus replayed, doctests)"
cargo test --workspace --release

stage "gravkernel without its default features (no rayon, no serde): unit tests"
cargo test --release --quiet -p gravkernel --no-default-features --lib

# The benchmarks are not linked here: clippy --all-targets above type-checks them, and
# linking them with LTO cost about 110 s of a first run for nothing the checks do not see.

stage "cargo doc (no warnings)"
RUSTDOCFLAGS=-Dwarnings cargo doc --no-deps --workspace

stage "examples/embed_table2: gravkernel in a plain Rust binary"
cargo run --quiet --release -p gravkernel --example embed_table2 > /dev/null
stage "examples/time_domain: rotors on speed profiles, checked against Sweep::response"
cargo run --quiet --release -p gravkernel --example time_domain > /dev/null

stage "build the distribution: manylinux wheel and sdist, twine check, auditwheel (scripts/build-dist.sh)"
bash scripts/build-dist.sh "$dist"
wheel="$(ls "$dist"/gravpy-*.whl)"

stage "install the wheel with its test and docs requirements into $(command -v python3)"
python3 -m pip install --quiet --disable-pip-version-check "$wheel[test,docs]"
# The same version may already be installed: make sure the tests run this build.
python3 -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheel"

stage "the wheel in a fresh virtual environment: gravpy table2"
rm -rf target/wheel-venv
python3 -m venv target/wheel-venv
target/wheel-venv/bin/python -m pip install --quiet --disable-pip-version-check "$wheel"
(cd target && wheel-venv/bin/gravpy table2 --d0-count 7 | tail -n 3)

# mypy and stubtest (one core, about 30 s) run beside the next two stages, which use one core
# too; their output follows the site's, and a failure stops the run there.
typecheck_log="target/typecheck.log"
(python3 -m mypy && python3 -m mypy.stubtest gravpy._gravpy) > "$typecheck_log" 2>&1 &
typecheck_pid=$!
# Not left running if a stage fails or the run is interrupted meanwhile (the subshell and
# the mypy it runs).
trap 'pkill -P "$typecheck_pid" 2>/dev/null; kill "$typecheck_pid" 2>/dev/null || true' EXIT

stage "generated docs up to date, and the tutorial runs (mypy --strict and stubtest beside it)"
python3 scripts/gen_docs.py --check
tutorial_out="$(mktemp -d)"
python3 docs/tutorial.py --out "$tutorial_out" > "$tutorial_out/log" || { cat "$tutorial_out/log"; exit 1; }
tail -n 1 "$tutorial_out/log"
rm -rf "$tutorial_out"

stage "documentation site: sphinx-build -W (API reference, guide, design, gallery drawn now)"
rm -rf "$docs_out"  # a fresh build: an incremental one would not repeat the warnings of unchanged pages
python3 -m sphinx -W -q -b html docs "$docs_out"
echo "site in $docs_out/index.html"

stage "mypy --strict and stubtest: their result"
typecheck_status=0
wait "$typecheck_pid" || typecheck_status=$?
trap - EXIT
cat "$typecheck_log"
[ "$typecheck_status" -eq 0 ]

stage "pytest on up to 4 processes (last, so that its summary closes the run)"
# The package lives in python/, not at the root, so this tests the installed wheel. Most tests
# leave a core idle (they wait for a child process, or run Python between short kernel calls):
# one pytest process kept 2 cores 114 % busy, two 159 %, in 232 s instead of 317. Each test
# file goes to one process (--dist loadfile), so a module's fixtures are computed once.
python3 -m pytest python_tests -q --numprocesses auto --maxprocesses 4 --dist loadfile
