#!/usr/bin/env bash
# Every test of gravpy. CI (.ci/run) calls exactly this script; the README names it.
#
# What it installs: into the Python that runs it (python3 on PATH; use a virtual environment
# if you do not want that), the gravpy wheel it builds and the test and docs requirements
# (pytest, pytest-xdist, hypothesis, mypy, matplotlib, dask, xarray, pandas, sphinx, myst-parser, numpydoc)
# at the versions pinned in scripts/test-constraints.txt (GRAVPY_TEST_CONSTRAINTS= : unpinned);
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

# Jobs that run beside the stages: `background NAME LOG COMMAND...` starts one, `await NAME`
# prints its log and fails the run if it failed. The two cores are not both busy through every
# stage (a crate's last codegen unit, a linker, a single-threaded Python step), and a job beside
# it fills the idle one. Each job is a process group of its own (`set -m`), which a run that
# ends early (a failed stage, Ctrl-C) stops whole: a job started with `&` ignores the terminal's
# SIGINT, and cargo starts new compilers faster than a walk of its process tree could catch
# them. Its stdin is /dev/null, so that it never stops to read the terminal.
declare -A background_pid=() background_log=()
background() {
  local name="$1" log="$2"
  shift 2
  set -m
  "$@" > "$log" 2>&1 < /dev/null &
  set +m
  background_pid[$name]=$!
  background_log[$name]="$log"
}
await() {
  local status=0
  wait "${background_pid[$1]}" || status=$?
  unset "background_pid[$1]"
  cat "${background_log[$1]}"
  return "$status"
}
stop_background() {
  local pid
  for pid in ${background_pid[@]+"${background_pid[@]}"}; do
    # Only a job that has not ended: the number of one that has may name another process now.
    if [ "$(ps -o ppid= -p "$pid" 2>/dev/null | tr -d ' ')" = "$$" ]; then
      kill -TERM -- "-$pid" 2>/dev/null || true
    fi
  done
}
trap stop_background EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

dist="target/dist-out"
docs_out="target/docs-html"
mkdir -p target

# The distribution's build compiles every dependency a second time, in its own target directory
# with its own profile and linker (scripts/build-dist.sh): it runs beside the Rust stages.
background dist target/build-dist.log bash scripts/build-dist.sh "$dist"

stage "cargo fmt --check"
cargo fmt --all --check

stage "cargo clippy -D warnings (every target: library, tests, examples, benchmarks)"
cargo clippy --workspace --all-targets -- -D warnings
# The extension alone builds gravkernel with fewer features (no `schema`) than the workspace.
cargo clippy --quiet -p gravpy -- -D warnings

# The release tests build with the test-release profile: release's optimisation, built in
# parallel (Cargo.toml).
stage "cargo test --profile test-release (physics at full size, the fuzz corpus replayed, doctests)"
cargo test --workspace --profile test-release

stage "gravkernel without its default features (no rayon, no serde): unit tests"
cargo test --profile test-release --quiet -p gravkernel --no-default-features --lib

# The benchmarks are not linked here: clippy --all-targets above type-checks them, and
# linking them with LTO cost about 110 s of a first run for nothing the checks do not see.

stage "cargo doc (no warnings)"
RUSTDOCFLAGS=-Dwarnings cargo doc --no-deps --workspace

# `cargo test` built the examples with the workspace's features (this build is a no-op after
# it); `cargo run -p gravkernel` would resolve gravkernel's alone and compile nalgebra and the
# engine again (about 50 s) to run them.
cargo build --quiet --workspace --profile test-release --examples
examples="$(cargo metadata --no-deps --format-version 1 |
  python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')/test-release/examples"
stage "examples/embed_table2: gravkernel in a plain Rust binary"
"$examples/embed_table2" > /dev/null
stage "examples/time_domain: rotors on speed profiles, checked against Sweep::response"
"$examples/time_domain" > /dev/null

stage "the distribution: manylinux wheel and sdist, twine check, auditwheel (scripts/build-dist.sh, beside the stages above)"
await dist
wheel="$(ls "$dist"/gravpy-*.whl)"

stage "install the wheel with its test and docs requirements into $(command -v python3)"
# At pinned versions: a new mypy, numpy or pytest on the package index must not change the
# verdict of the same commit (scripts/test-constraints.txt says how to update them).
constraints="${GRAVPY_TEST_CONSTRAINTS-scripts/test-constraints.txt}"
python3 -m pip install --quiet --disable-pip-version-check ${constraints:+-c "$constraints"} "$wheel[test,docs]"
# The same version may already be installed: make sure the tests run this build.
python3 -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheel"

stage "the wheel in a fresh virtual environment: gravpy table2"
rm -rf target/wheel-venv
# A venv without its own pip, filled by this pip (--python, pip >= 22.3): ensurepip and
# compiling numpy's bytecode took 20 of this stage's 32 s. An older pip fills a venv with its own.
if python3 -m pip --help | grep -q -- '--python <python>'; then
  python3 -m venv --without-pip target/wheel-venv
  python3 -m pip --python target/wheel-venv/bin/python install --quiet --disable-pip-version-check \
    --no-compile "$wheel"
else
  python3 -m venv target/wheel-venv
  target/wheel-venv/bin/python -m pip install --quiet --disable-pip-version-check --no-compile "$wheel"
fi
(cd target && wheel-venv/bin/gravpy table2 --d0-count 7 | tail -n 3)

# Three single-threaded checks, two of them beside the site's build: mypy (about 30 s, 1 s with
# its cache) then stubtest (about 30 s), the tutorial (about 20 s) and sphinx (30-50 s).
background typecheck target/typecheck.log bash -c \
  'python3 -m mypy && python3 -m mypy.stubtest gravpy._gravpy --mypy-config-file scripts/stubtest.ini'
tutorial_out="target/tutorial-output"
rm -rf "$tutorial_out"
background tutorial target/tutorial.log python3 docs/tutorial.py --out "$tutorial_out"

stage "generated docs up to date; the site: sphinx-build -W (API reference, guide, design, gallery drawn now)"
python3 scripts/gen_docs.py --check
rm -rf "$docs_out"  # a fresh build: an incremental one would not repeat the warnings of unchanged pages
python3 -m sphinx -W -q -b html docs "$docs_out"
echo "site in $docs_out/index.html"

stage "the tutorial runs (docs/tutorial.py)"
await tutorial > /dev/null || { cat "${background_log[tutorial]}"; false; }
tail -n 1 "${background_log[tutorial]}"

stage "mypy --strict and stubtest"
await typecheck

stage "pytest on up to 4 processes (last, so that its summary closes the run)"
# The package lives in python/, not at the root, so this tests the installed wheel. Most tests
# leave a core idle (they wait for a child process, or run Python between short kernel calls):
# one pytest process kept 2 cores 114 % busy, two 159 %, in 232 s instead of 317. Each test
# file goes to one process (--dist loadfile), so a module's fixtures are computed once.
python3 -m pytest python_tests -q --numprocesses auto --maxprocesses 4 --dist loadfile
