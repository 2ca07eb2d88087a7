#!/bin/sh
# The linker of the distributed wheel (scripts/build-dist.sh): zig's cc against glibc 2.17, so
# that the extension needs no newer glibc than manylinux2014 allows, but unwinding through the
# system's libgcc_s, as every C and C++ library on the machine does.
#
# zig (and maturin's --zig, which rewrites -lgcc_s as -lunwind) would link its own copy of
# LLVM's libunwind into the extension instead. glibc's pthread_exit unwinds with libgcc_s:
# CPython < 3.14 ends a thread with it when the thread takes the GIL back while the
# interpreter finalises, and the extension's frames were then handed to the other unwinder's
# routines, which crashed the process (SIGSEGV at exit in 37 of 40 runs with daemon threads
# sweeping). libgcc_s.so.1 is on manylinux's list of libraries a wheel may need.
#
# GRAVPY_ZIG_PYTHON: the Python with the ziglang package (build-dist.sh sets it);
# GRAVPY_LIBGCC_S: the libgcc_s.so.1 to link (default: the system C compiler's).
set -eu
libgcc_s="${GRAVPY_LIBGCC_S:-$(cc -print-file-name=libgcc_s.so.1 2>/dev/null || true)}"
if [ ! -f "$libgcc_s" ]; then
  echo "zigcc-manylinux2014.sh: no libgcc_s.so.1 (from 'cc -print-file-name'); install a C" \
    "compiler (gcc) or set GRAVPY_LIBGCC_S to the file" >&2
  exit 2
fi
for arg in "$@"; do
  shift
  case "$arg" in
    # The system's libgcc_s.so.1 may itself need a newer glibc (_dl_find_object, 2.35): the
    # machine that loads the extension supplies its own libgcc_s, built for its own glibc.
    -lgcc_s) set -- "$@" "$libgcc_s" -Wl,--allow-shlib-undefined ;;
    *) set -- "$@" "$arg" ;;
  esac
done
exec "${GRAVPY_ZIG_PYTHON:?}" -m ziglang cc -target x86_64-linux-gnu.2.17 "$@"
