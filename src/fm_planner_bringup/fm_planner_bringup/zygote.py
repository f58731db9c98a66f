"""Node processes forked from a process that has already imported them (a "zygote").

A lockstep benchmark mission costs a few CPU seconds, and a fresh Python process spends
0.4-0.7 of them importing rclpy, numpy, pymavlink and its node module before its node
exists (``python -X importtime``: the executor 0.64 s, the simulator 0.44 s on the 2-core
dev machine); a mission starts at least two such processes. A benchmark worker therefore
starts one :class:`Zygote` that imports the nodes' thread-free modules once
(``mission.ZYGOTE_PRELOAD``: rclpy, pymavlink, numpy, the messages, the node modules),
and the supervisor (:class:`~fm_planner_bringup.launcher.Supervisor`) has every node
process of every later mission forked from it instead of started with ``exec``.

Each child is still a process of its own, as with ``exec``: its own PID and process group,
its own rclpy context and DDS participant (the zygote imports rclpy but never initialises
it: no DDS thread exists before the fork; the only threads it has besides its own are
lttng-ust's, whose fork protocol it follows, see :class:`LttngFork`), the spec's command line in
``sys.argv``, its environment and working directory, stdout and stderr into a pipe the
supervisor reads, its exit status as ``subprocess.Popen`` reports it (negative: killed by
that signal), and a normal interpreter exit (atexit handlers, non-daemon threads joined).
What it skips is the interpreter start and the imports. Only console scripts written by
setuptools (``# EASY-INSTALL-ENTRY-SCRIPT``: the nodes' ``ros2 run`` executables) are
forked; anything else, and every process while ``FMP_PROFILE_DIR`` profiles them, is
started as before.

The zygote runs one thread of its own: it reads spawn requests (JSON, and the child's output pipe
as an ``SCM_RIGHTS`` file descriptor) from a ``SOCK_SEQPACKET`` socket pair, forks, answers
with the PID, and reports each child's exit status when it reaps it (woken by SIGCHLD).
It dies with its parent (``PR_SET_PDEATHSIG``), and its children with it.
"""

from __future__ import annotations

import functools
import importlib
import json
import os
import re
import select
import signal
import socket
import subprocess
import sys
import threading
from typing import Callable, Sequence

#: Where the zygote finds its end of the socket pair (the parent sets it).
FD_ENV = 'FMP_ZYGOTE_FD'
_MAX_MSG = 1 << 20


class ZygoteError(RuntimeError):
    """The zygote is gone or did not answer."""


@functools.lru_cache(maxsize=None)
def console_entry(script: str) -> str | None:
    """``'module:function'`` of a setuptools console script (None: not one, e.g. a
    shell script or a file that does not exist)."""
    try:
        with open(script, 'r', encoding='utf-8', errors='replace') as f:
            head = f.read(4096)
    except OSError:
        return None
    m = re.search(r"EASY-INSTALL-ENTRY-SCRIPT: '([^']+)','console_scripts','([^']+)'", head)
    if m is None:
        return None
    from importlib.metadata import PackageNotFoundError, distribution
    try:
        eps = distribution(m.group(1)).entry_points
    except PackageNotFoundError:
        return None
    for ep in eps:
        if ep.group == 'console_scripts' and ep.name == m.group(2):
            return ep.value
    return None


def _resolve(entry: str) -> Callable[[], object]:
    module, _, attr = entry.partition(':')
    obj = importlib.import_module(module.strip())
    for part in attr.strip().split('.'):
        obj = getattr(obj, part)
    return obj


# -- the parent's side ---------------------------------------------------------------------

class ZygoteProcess:
    """A forked child as the supervisor sees it (the parts of ``subprocess.Popen`` it
    uses): ``pid``, ``stdout`` (text, line by line), ``poll()``, ``wait(timeout)``."""

    def __init__(self, zygote: 'Zygote', rid: int, pid: int, stdout):
        self._zygote = zygote
        #: The zygote's id of this child: its exit is reported under it, never under the
        #: pid, which the kernel hands out again (pid_max 32768 here: a protocol run
        #: reused pids within the hour, and a new child looked exited with an old one's
        #: code, was left running and flew on in the next mission's ROS domain).
        self.rid = rid
        self.pid = pid
        self.stdout = stdout
        self.returncode: int | None = None

    def poll(self) -> int | None:
        if self.returncode is None:
            self.returncode = self._zygote._exit_code(self.rid, self.pid, 0.0)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        if self.returncode is None:
            self.returncode = self._zygote._exit_code(self.rid, self.pid, timeout)
        if self.returncode is None:
            raise subprocess.TimeoutExpired(f'pid {self.pid}', timeout)
        return self.returncode


class Zygote:
    """A zygote process that has imported ``preload`` (module names), and forks children.

    Args:
        preload: modules to import once (e.g. the nodes' entry modules).
    """

    def __init__(self, preload: Sequence[str] = ()):
        from .launcher import _child_setup
        self.preload = list(dict.fromkeys(preload))
        self._sock, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        # numpy's OpenBLAS starts its worker threads when it loads unless told to use
        # one: the zygote must stay single-threaded (see main). Its children inherit
        # single-threaded BLAS (their arrays are a few numbers, or image-wide elementwise).
        self._proc = subprocess.Popen(
            [sys.executable, '-m', 'fm_planner_bringup.zygote', *self.preload],
            pass_fds=[theirs.fileno()], stdin=subprocess.DEVNULL,
            env={**os.environ, FD_ENV: str(theirs.fileno()), 'OPENBLAS_NUM_THREADS': '1'},
            preexec_fn=functools.partial(_child_setup, None, 0))
        theirs.close()
        self._cond = threading.Condition()
        self._next_id = 0
        self._pids: dict[int, int] = {}       # request id -> pid
        self._exits: dict[int, int] = {}      # request id -> exit status (Popen's convention)
        self._dead: str | None = None
        self._abandoned: set[int] = set()     # request ids spawn() gave up waiting for
        self._send_lock = threading.Lock()
        self._reader = threading.Thread(target=self._read, name='zygote-reader', daemon=True)
        self._reader.start()
        #: Children forked so far.
        self.spawned = 0

    def _read(self) -> None:
        while True:
            try:
                data = self._sock.recv(_MAX_MSG)
            except OSError as e:
                data, why = b'', repr(e)
            else:
                why = 'the zygote process exited'
            if not data:
                with self._cond:
                    self._dead = why
                    self._cond.notify_all()
                return
            msg = json.loads(data)
            with self._cond:
                if 'exit' in msg:
                    if int(msg['id']) in self._abandoned:
                        self._abandoned.discard(int(msg['id']))
                    else:
                        self._exits[int(msg['id'])] = int(msg['code'])
                elif int(msg['id']) in self._abandoned:
                    _kill(int(msg['pid']))
                else:
                    self._pids[int(msg['id'])] = int(msg['pid'])
                self._cond.notify_all()

    @property
    def alive(self) -> bool:
        return self._dead is None and self._proc.poll() is None

    def spawn(self, cmd: Sequence[str], env: dict, cwd: str | None = None,
              nice: int | None = None, rt_priority: int = 0,
              timeout: float = 60.0, entry: str | None = None) -> ZygoteProcess:
        """Fork a child that runs the console script ``cmd[0]`` (or ``entry``,
        ``'module:function'``) with ``cmd`` as its ``sys.argv`` and ``env`` as its whole
        environment.

        Raises:
            ZygoteError: ``cmd[0]`` is not a console script, or the zygote is gone or
                did not answer within ``timeout`` [s] (it may still be importing)."""
        entry = entry or console_entry(str(cmd[0]))
        if entry is None:
            raise ZygoteError(f'{cmd[0]} is not a setuptools console script')
        if not self.alive:
            raise ZygoteError(f'the zygote is gone: {self._dead or "exited"}')
        r, w = os.pipe()
        with self._cond:
            self._next_id += 1
            rid = self._next_id
        # An exec'd child inherits an ignored SIGINT (Python keeps it ignored), else
        # Python installs its KeyboardInterrupt handler: the same for a forked one.
        req = {'id': rid, 'entry': entry, 'argv': [str(c) for c in cmd], 'env': dict(env),
               'cwd': cwd or os.getcwd(), 'nice': nice, 'rt_priority': rt_priority,
               'sigint_ignored': signal.getsignal(signal.SIGINT) is signal.SIG_IGN}
        try:
            with self._send_lock:
                socket.send_fds(self._sock, [json.dumps(req).encode()], [w])
        except OSError as e:
            os.close(r)
            raise ZygoteError(f'the zygote is gone: {e!r}') from e
        finally:
            os.close(w)      # the child holds the write end now: EOF when it exits
        with self._cond:
            ok = self._cond.wait_for(lambda: rid in self._pids or self._dead is not None,
                                     timeout)
            pid = self._pids.pop(rid, None)
            if pid is None:
                # Given up on: if the fork comes after all, the child is killed at once
                # (no one supervises it; it would fly on unseen).
                self._abandoned.add(rid)
        if not ok or pid is None:
            os.close(r)
            raise ZygoteError(f'the zygote did not fork within {timeout:.0f} s'
                              if not ok else f'the zygote is gone: {self._dead}')
        self.spawned += 1
        return ZygoteProcess(self, rid, pid, os.fdopen(r, 'r', encoding='utf-8',
                                                  errors='replace'))

    def _exit_code(self, rid: int, pid: int, timeout: float | None) -> int | None:
        with self._cond:
            self._cond.wait_for(lambda: rid in self._exits or self._dead is not None,
                                timeout)
            if rid in self._exits:
                return self._exits.pop(rid)
            if self._dead is not None:
                # The zygote died without reporting it: its children got SIGTERM.
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    return -signal.SIGTERM
                except PermissionError:
                    pass
            return None

    def stop(self) -> None:
        """Stop the zygote (its children get SIGTERM: stop them first)."""
        try:
            self._sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
        self._sock.close()
        try:
            self._proc.wait(5.0)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait(5.0)


def _kill(pid: int) -> None:
    """SIGKILL a child and its process group (it may not have made its own yet)."""
    for kill in (lambda: os.killpg(pid, signal.SIGKILL), lambda: os.kill(pid, signal.SIGKILL)):
        try:
            kill()
        except (ProcessLookupError, PermissionError):
            pass


# -- the zygote's side ---------------------------------------------------------------------

def _child(req: dict, out_fd: int) -> Callable[[], object]:
    """In the forked child: become the requested process; returns its main function."""
    from .launcher import _child_setup
    signal.set_wakeup_fd(-1)
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN if req.get('sigint_ignored')
                  else signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _child_setup(req.get('nice'), int(req.get('rt_priority') or 0))
    os.dup2(out_fd, 1)
    os.dup2(out_fd, 2)
    os.close(out_fd)
    # A crash in C (SIGSEGV, SIGABRT...) leaves every thread's Python stack in the log.
    import faulthandler
    faulthandler.enable(all_threads=True)
    null = os.open(os.devnull, os.O_RDONLY)
    os.dup2(null, 0)
    os.close(null)
    os.chdir(req['cwd'])
    os.environ.clear()
    os.environ.update(req['env'])
    sys.argv = list(req['argv'])
    _set_name(os.path.basename(sys.argv[0]))
    return _resolve(req['entry'])


def _set_name(name: str) -> None:
    """The process's name as ``top`` and ``ps -o comm`` show it (``PR_SET_NAME``, 15
    bytes); its command line stays the zygote's."""
    try:
        import ctypes
        ctypes.CDLL('libc.so.6', use_errno=True).prctl(15, name.encode()[:15], 0, 0, 0)
    except (OSError, AttributeError):
        pass


def _serve(sock: socket.socket) -> Callable[[], object] | None:
    """Fork on request until the parent hangs up (None); in a child, its main function."""
    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_w, False)
    signal.signal(signal.SIGCHLD, lambda *_: None)   # set_wakeup_fd needs a handler
    signal.set_wakeup_fd(wake_w)
    children: dict[int, int] = {}    # pid -> request id (a pid is ours until reaped)
    while True:
        for pid, rid in list(children.items()):
            try:
                done, status = os.waitpid(pid, os.WNOHANG)
            except ChildProcessError:
                done, status = pid, 0
            if done:
                del children[pid]
                sock.send(json.dumps({'exit': pid, 'id': rid,
                                      'code': os.waitstatus_to_exitcode(status)}).encode())
        try:
            ready, _, _ = select.select([sock, wake_r], [], [])
        except InterruptedError:
            continue
        if wake_r in ready:
            os.read(wake_r, 4096)
        if sock not in ready:
            continue
        data, fds, _flags, _addr = socket.recv_fds(sock, _MAX_MSG, 4)
        if not data:
            return None
        req = json.loads(data)
        pid = _fork()
        if pid == 0:
            sock.close()
            os.close(wake_r)
            os.close(wake_w)
            return _child(req, fds[0])
        for fd in fds:
            os.close(fd)
        children[pid] = int(req['id'])
        sock.send(json.dumps({'id': req['id'], 'pid': pid}).encode())


class LttngFork:
    """lttng-ust's fork protocol, for a process that has loaded it.

    ROS 2's tracing (``tracetools``) links LTTng-UST into rcl, the rmw and rclpy's
    extension; loading it starts its listener threads (here two: the global and the
    per-user session daemon's; they wait for a daemon that is not running). A fork keeps
    only the forking thread, so lttng-ust's own rule applies (what its
    ``liblttng-ust-fork.so`` preload does around ``fork``): ``ust_before_fork`` takes its
    locks and blocks signals, ``ust_after_fork_parent`` releases them, and
    ``ust_after_fork_child`` resets the child's copy and starts the child's own listener
    threads. With that, the zygote can import rclpy (0.07 CPU-s, rclpy.node 0.03 more)
    once instead of every node process after its fork."""

    #: The library's file (``liblttng-ust.so`` or a wheel's ``liblttng-ust-<hash>.so``;
    #: not ``liblttng-ust-tracepoint``).
    PATTERN = re.compile(r'/liblttng-ust(-[0-9a-f]{8})?\.so[.0-9]*$')

    def __init__(self, path: str):
        import ctypes
        self.path = path
        lib = ctypes.CDLL(path)     # already loaded: the same handle
        names = [('lttng_ust_before_fork', 'lttng_ust_after_fork_parent',
                  'lttng_ust_after_fork_child'),
                 ('ust_before_fork', 'ust_after_fork_parent', 'ust_after_fork_child')]
        for before, parent, child in names:
            if hasattr(lib, before):
                self._before, self._parent, self._child = (
                    getattr(lib, before), getattr(lib, parent), getattr(lib, child))
                break
        else:
            raise OSError(f'{path} has no fork hooks')
        self._sigset = ctypes.create_string_buffer(128)    # sigset_t (glibc: 1024 bits)

    @staticmethod
    def loaded() -> str | None:
        """The path of the lttng-ust library this process has mapped (None: none)."""
        try:
            with open('/proc/self/maps', encoding='utf-8', errors='replace') as f:
                for line in f:
                    path = line.split(maxsplit=5)[-1].strip()
                    if LttngFork.PATTERN.search(path):
                        return path
        except OSError:
            pass
        return None

    def before(self) -> None:
        self._before(self._sigset)

    def after(self, child: bool) -> None:
        (self._child if child else self._parent)(self._sigset)


#: Set by :func:`main` when the preload loaded lttng-ust (its threads are allowed).
_LTTNG: LttngFork | None = None


def _fork() -> int:
    """``os.fork()``, with lttng-ust's fork protocol where it is loaded."""
    if _LTTNG is None:
        return os.fork()
    _LTTNG.before()
    try:
        pid = os.fork()
    except BaseException:
        _LTTNG.after(child=False)
        raise
    _LTTNG.after(child=pid == 0)
    return pid


def import_preload(modules: Sequence[str]) -> tuple[int, str]:
    """Import ``modules`` in order; returns (the threads they started that a fork may
    leave behind, '' or why the zygote must not fork).

    The only ones allowed are lttng-ust's listener threads, started by the module that
    loaded it (see :class:`LttngFork`); any other thread (rclpy's executor, OpenBLAS
    workers, a module's own) would be lost in every child with whatever it held."""
    global _LTTNG
    allowed = 0
    for module in modules:
        before, had_lttng = threads(), LttngFork.loaded() is not None
        importlib.import_module(module)
        started = threads() - before
        if started <= 0:
            continue
        path = LttngFork.loaded()
        if had_lttng or path is None or started > 2:
            return allowed, (f'{started} thread(s) started by importing {module!r} (a module '
                             f'that starts threads, e.g. a thread pool)')
        try:
            _LTTNG = LttngFork(path)
        except OSError as e:
            return allowed, f'{module!r} loaded lttng-ust, whose fork hooks are missing: {e}'
        allowed += started
    return allowed, ''


def threads() -> int:
    """This process's thread count (Linux: /proc; 1 where it cannot be read)."""
    try:
        return len(os.listdir('/proc/self/task'))
    except OSError:
        return 1


def load_type_support(modules: Sequence[str]) -> int:
    """Load the C type support of every message and service in the ROS interface
    modules among ``modules`` (names ending in ``.msg`` / ``.srv``); returns how many.

    A node loads it at its first publisher, subscription or service of each type (a
    library per package, then a handle per type): 0.07 CPU-s of every forked node's
    start-up, measured on the dev machine (participant 0.082 -> 0.048 s, a publisher
    0.005 -> 0.001 s). Loading it starts no thread, so the zygote can do it once."""
    import inspect
    n = 0
    for name in modules:
        if not name.endswith(('.msg', '.srv')):
            continue
        for cls in vars(importlib.import_module(name)).values():
            load = getattr(type(cls), '__import_type_support__', None)
            if inspect.isclass(cls) and load is not None:
                load()
                n += 1
    return n


def warm_caller_lookup() -> int:
    """Fill :mod:`inspect`'s file -> module cache for every imported module; returns how
    many modules it maps.

    rclpy's logger looks up its caller's source line (``inspect.getframeinfo``) at every
    call; the first lookup in a process maps every module in ``sys.modules`` to its real
    path: 0.067 CPU-s at each forked node's first log line (measured on the dev machine
    after the preload; later lines 0.45 ms). Done once here, a child maps only what it
    imports after the fork (rclpy)."""
    import inspect
    inspect.getframeinfo(sys._getframe())
    return len(inspect.modulesbyfile)


def freeze_heap() -> int:
    """Collect, then move every object to the garbage collector's permanent generation
    (``gc.freeze``); returns how many.

    A child's full collection would otherwise walk every object the fork shared and write
    to each one's header: 0.06 CPU-s and 5,700 copied pages per collection (dev machine,
    after the preload); frozen, 15 pages."""
    import gc
    gc.collect()
    gc.freeze()
    return gc.get_freeze_count()


def main(argv: list[str] | None = None):
    argv = list(sys.argv[1:] if argv is None else argv)
    sock = socket.socket(fileno=int(os.environ.pop(FD_ENV)))
    signal.signal(signal.SIGINT, signal.SIG_IGN)    # the parent stops it (and Ctrl-C it)
    allowed, refused = import_preload(argv)
    load_type_support(argv)
    warm_caller_lookup()
    freeze_heap()     # last: after it, nothing the zygote allocates is collected
    n = threads()
    if not refused and n > 1 + allowed:
        refused = f'{n - 1 - allowed} thread(s) started while loading the type support'
    if refused:
        # A fork keeps only the forking thread: what the others held (a lock, a queue
        # they serve) would be lost in every child. The parent execs instead.
        print(f'zygote: {refused}: not forking', file=sys.stderr, flush=True)
        return 3
    child = _serve(sock)
    if child is None:
        return 0
    # In a child: its main's return value goes to sys.exit, as in a console script.
    try:
        code = child()
    except SystemExit as e:
        code = e.code
    _exit_without_finalising(code)


def _exit_without_finalising(code) -> None:
    """End a forked child as the interpreter would after ``sys.exit(code)``: join its
    non-daemon threads, run its atexit handlers, flush, exit status as ``sys.exit`` gives
    it; but skip the finalisation of every module and object it inherited from the
    zygote. That took 0.27-0.3 s of CPU and wall time after each node's own clean-up
    (an executor: 0.02 s of clean-up, exit 0.29 s later), freeing objects whose pages
    the fork shared: every write a copy. An exception other than SystemExit is not
    caught here: it ends the child the usual way (traceback, status 1; SIGINT's
    KeyboardInterrupt as an exec'd Python ends)."""
    import atexit
    if code is None:
        status = 0
    elif isinstance(code, int):
        status = code & 0xFF
    else:
        print(code, file=sys.stderr)
        status = 1
    threading._shutdown()   # what the interpreter's own exit does first
    atexit._run_exitfuncs()
    for f in (sys.stdout, sys.stderr):
        try:
            f.flush()
        except (OSError, ValueError):
            pass
    os._exit(status)


if __name__ == '__main__':
    sys.exit(main())
