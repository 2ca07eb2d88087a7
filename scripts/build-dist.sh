#!/usr/bin/env bash
# Build gravpy's distributable artifacts into DIR and check them:
#
#   bash scripts/build-dist.sh DIR
#
# - a wheel for CPython >= 3.9 (one abi3 wheel for every version) with a manylinux_2_17
#   (manylinux2014) platform tag, so that pip installs it on any x86-64 Linux with glibc >= 2.17.
#   The extension is linked against that old glibc by zig (the `ziglang` package from PyPI,
#   through scripts/zigcc-manylinux2014.sh, which keeps the system's libgcc_s as the
#   unwinder), which needs neither docker nor a manylinux image; it is built with the `dist`
#   profile (fat LTO) and stripped;
# - a source distribution (sdist), from which pip builds the same package with Rust >= 1.89;
# - `twine check --strict` on both (metadata and README render as PyPI would), and
#   `auditwheel show` on the wheel (which glibc symbol versions it needs, hence which tag).
#
# The tools (maturin, ziglang, twine, auditwheel) go into their own virtual environment,
# target/dist-tools (override with GRAVPY_DIST_TOOLS), not into your Python. The Rust build
# uses its own target directory, target/dist (CARGO_TARGET_DIR overrides), because the zig
# toolchain's artifacts cannot be shared with the ordinary build. A first run compiles every
# dependency once (a few minutes on two cores); later runs reuse them.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [ $# -ne 1 ] || [ -z "$1" ]; then
  echo "usage: bash scripts/build-dist.sh DIR" >&2
  exit 2
fi
out="$1"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

step() { printf '\n--> %s\n' "$*"; }

tools="${GRAVPY_DIST_TOOLS:-$PWD/target/dist-tools}"
step "tools in $tools: maturin, ziglang, twine, auditwheel"
if [ ! -x "$tools/bin/python" ]; then
  python3 -m venv "$tools"
fi
if ! "$tools/bin/python" -c "import maturin, ziglang, twine, auditwheel" 2>/dev/null; then
  "$tools/bin/python" -m pip install --quiet --disable-pip-version-check \
    "maturin>=1.9.4,<2" "ziglang>=0.13" "twine>=6.1" "auditwheel>=6.1"
fi
maturin="$tools/bin/maturin"
export PATH="$tools/bin:$PATH"

# Only this build's artifacts are checked below.
rm -f "$out"/gravpy-*.whl "$out"/gravpy-*.tar.gz

step "wheel: abi3, manylinux_2_17 through zig (unwinding through libgcc_s), profile dist, stripped"
# Not maturin's --zig: it links zig's own unwinder into the extension, which glibc's
# pthread_exit cannot unwind through (see scripts/zigcc-manylinux2014.sh).
CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target/dist}" \
  CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_LINKER="$PWD/scripts/zigcc-manylinux2014.sh" \
  GRAVPY_ZIG_PYTHON="$tools/bin/python" \
  "$maturin" build --profile dist --strip --target x86_64-unknown-linux-gnu \
  --compatibility manylinux2014 --compression-level 9 --out "$out"

step "the extension unwinds through the system's libgcc_s, not a copy of its own"
python3 - "$(ls "$out"/gravpy-*.whl)" <<'PY'
import subprocess, sys, tempfile, zipfile
with zipfile.ZipFile(sys.argv[1]) as wheel, tempfile.TemporaryDirectory() as tmp:
    name = next(n for n in wheel.namelist() if n.endswith(".so"))
    so = wheel.extract(name, tmp)
    needed = subprocess.run(["readelf", "-d", so], capture_output=True, text=True, check=True).stdout
    imported = subprocess.run(["nm", "-D", "--undefined-only", so], capture_output=True, text=True,
                              check=True).stdout
# With an unwinder of its own, the extension neither needs libgcc_s nor imports _Unwind_*.
if "libgcc_s.so.1" not in needed or "_Unwind_RaiseException@GCC" not in imported:
    sys.exit(f"{name}: links its own unwinder instead of libgcc_s.so.1 (see scripts/zigcc-manylinux2014.sh)")
print(f"{name}: needs libgcc_s.so.1 and imports its _Unwind_* from it")
PY

step "sdist"
"$maturin" sdist --out "$out"

wheel="$(ls "$out"/gravpy-*.whl)"
sdist="$(ls "$out"/gravpy-*.tar.gz)"

step "twine check --strict"
"$tools/bin/twine" check --strict "$wheel" "$sdist"

step "auditwheel show"
"$tools/bin/auditwheel" show "$wheel"

step "artifacts"
for f in "$wheel" "$sdist"; do
  printf '%s  %s bytes\n' "$(basename "$f")" "$(stat -c %s "$f")"
done
