"""A fork server for the hostile suite's ``python -m gravpy`` children.

Each of the suite's ~400 children would otherwise spend about 0.5 s of CPU starting Python and
importing numpy and gravpy before it does its few milliseconds of work. This server does those
imports once and forks a child per job. A forked child is still a process of its own: its exit
status, its stdout and stderr (the caller's pipes, passed over the socket), its session (a
timeout kills its whole process group), its working directory and its file-size limit are what
the test sees. What a fork cannot reproduce starts a real interpreter instead (the caller
decides, see ``_hostile.forkable``): another environment (an encoding, a missing optional
package), a script, an address-space limit (the server's imports already use part of it) and
dropped capabilities (they take effect at exec).

Protocol, over a Unix stream socket whose descriptor is ``argv[1]``:

- the caller sends one JSON job (``args``, ``cwd``, ``file_size_limit``, ``close_stdout``)
  with three descriptors (stdin, stdout, stderr) and gets back ``{"pid": N}``;
- when a child ends, the server sends ``{"exit": N, "status": S}``, S as ``Popen.returncode``
  (negative for a signal).

Every message is one line. The server ends when the socket closes.
"""

from __future__ import annotations

import io
import json
import os
import resource
import selectors
import signal
import socket
import sys
import traceback


def _run_child(job: dict, fds: list[int]) -> None:
    """In the forked child: become the job's process, run the CLI, exit with its status."""
    code = 1
    try:
        os.setsid()
        for sig in (signal.SIGCHLD, signal.SIGTERM, signal.SIGPIPE, signal.SIGXFSZ):
            signal.signal(sig, signal.SIG_DFL)
        # What a fresh interpreter installs: SIGPIPE ignored (write() fails with EPIPE
        # instead), SIGINT raising KeyboardInterrupt.
        signal.signal(signal.SIGPIPE, signal.SIG_IGN)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
        for fd in fds:
            if fd > 2:
                os.close(fd)
        # New standard streams on the new descriptors, as an interpreter makes them at start-up
        # (the server's were made for its own, /dev/null, which can seek; a pipe cannot).
        _reopen_standard_streams()
        os.chdir(job["cwd"])
        limit = job.get("file_size_limit")
        if limit is not None:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        if job.get("close_stdout"):
            # As an interpreter started with descriptor 1 closed: no sys.stdout at all.
            os.close(1)
            sys.stdout = sys.__stdout__ = None  # type: ignore[assignment]
        sys.argv = ["gravpy", *job["args"]]
        from gravpy.cli import main

        try:
            code = main(list(job["args"]))
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
        for stream in (sys.stdout, sys.stderr):
            if stream is not None:
                try:
                    stream.flush()
                except Exception:  # noqa: BLE001 - as the interpreter does at exit
                    code = 120
    except BaseException:  # noqa: BLE001 - what the interpreter would print and return
        traceback.print_exc()
        try:
            sys.stderr.flush()
        except Exception:  # noqa: BLE001
            pass
        code = 1
    os._exit(code)


def _text_stream(fd: int, mode: str, like: io.TextIOWrapper, line_buffering: bool) -> io.TextIOWrapper:
    raw = io.FileIO(fd, mode, closefd=False)
    buffered = io.BufferedReader(raw) if mode == "r" else io.BufferedWriter(raw)
    return io.TextIOWrapper(buffered, encoding=like.encoding, errors=like.errors,
                            line_buffering=line_buffering)


def _reopen_standard_streams() -> None:
    stdin = _text_stream(0, "r", sys.__stdin__, False)  # type: ignore[arg-type]
    stdout = _text_stream(1, "w", sys.__stdout__, False)  # type: ignore[arg-type]
    stderr = _text_stream(2, "w", sys.__stderr__, True)  # type: ignore[arg-type]
    sys.stdin = sys.__stdin__ = stdin
    sys.stdout = sys.__stdout__ = stdout
    sys.stderr = sys.__stderr__ = stderr


def _status(raw: int) -> int:
    return -os.WTERMSIG(raw) if os.WIFSIGNALED(raw) else os.WEXITSTATUS(raw)


def serve(sock: socket.socket) -> None:
    # The imports every child would repeat: gravpy.cli.app pulls in numpy and the engine, and
    # each command's run its own command module (gravpy.cli.app._COMMAND_MODULES); scipy and
    # matplotlib are what the fits and the figures import on first use.
    import importlib

    import gravpy.cli.app
    import scipy.optimize  # noqa: F401

    for name in gravpy.cli.app._COMMAND_MODULES:
        importlib.import_module(f"gravpy.cli.{name}")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401
    except ImportError:
        pass

    children: set[int] = set()
    sel = selectors.DefaultSelector()
    sel.register(sock, selectors.EVENT_READ)
    while True:
        for _ in sel.select(timeout=0.01):
            msg, fds, _flags, _addr = socket.recv_fds(sock, 1 << 20, 3)
            if not msg:
                return
            job = json.loads(msg)
            pid = os.fork()
            if pid == 0:
                sel.close()
                sock.close()
                _run_child(job, fds)
            for fd in fds:
                os.close(fd)
            children.add(pid)
            sock.sendall(json.dumps({"pid": pid}).encode() + b"\n")
        for pid in list(children):
            done, raw = os.waitpid(pid, os.WNOHANG)
            if done:
                children.discard(pid)
                sock.sendall(json.dumps({"exit": pid, "status": _status(raw)}).encode() + b"\n")


if __name__ == "__main__":
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the test runner's Ctrl-C is not for it
    serve(socket.socket(fileno=int(sys.argv[1])))
