"""Children forked from a zygote behave as exec'd ones (arguments, environment, working
directory, output, process group, exit status, signals), and a dead zygote falls back."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from fm_planner_bringup.launcher import ProcessSpec, Supervisor
from fm_planner_bringup.mission import NODES, ZYGOTE_PRELOAD, executable
from fm_planner_bringup.zygote import Zygote, ZygoteError, console_entry

CHILD = textwrap.dedent('''
    import os, signal, sys
    def main():
        print('argv', sys.argv[1:], 'env', os.environ.get('ZYGOTE_TEST'), 'cwd', os.getcwd(),
              'pgid', os.getpgid(0) == os.getpid(), flush=True)
        print('name', open('/proc/self/comm').read().strip(), flush=True)
        if 'wait' in sys.argv:
            print('waiting', flush=True)
            signal.pause()
        return int(sys.argv[1])
''')


@pytest.fixture
def zygote(tmp_path, monkeypatch):
    (tmp_path / 'zygote_child.py').write_text(CHILD)
    monkeypatch.setenv('PYTHONPATH', os.pathsep.join(
        [str(tmp_path)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    z = Zygote(['zygote_child'])
    yield z
    z.stop()


def test_console_entry_of_the_node_executables(tmp_path):
    assert console_entry(str(executable(*NODES['executor']))) == \
        'fm_planner_exec.executor_node:main'
    shell = tmp_path / 'run.sh'
    shell.write_text('#!/bin/sh\necho hi\n')
    assert console_entry(str(shell)) is None
    assert console_entry(str(tmp_path / 'missing')) is None


def test_child_gets_argv_env_cwd_and_its_exit_status(zygote, tmp_path):
    work = tmp_path / 'work'
    work.mkdir()
    p = zygote.spawn(['child', '3', 'x'], {**os.environ, 'ZYGOTE_TEST': 'yes'}, cwd=str(work),
                     entry='zygote_child:main')
    out = p.stdout.read()
    assert p.wait(30.0) == 3
    assert f"argv ['3', 'x'] env yes cwd {work} pgid True" in out
    assert 'name child' in out       # as top and ps -o comm show it
    p2 = zygote.spawn(['child', '0'], dict(os.environ), entry='zygote_child:main')
    assert 'env None' in p2.stdout.read()      # the environment is the request's only
    assert p2.wait(30.0) == 0
    assert zygote.spawned == 2



def test_a_child_ends_as_sys_exit_would_with_its_threads_and_atexit_handlers(tmp_path,
                                                                          monkeypatch):
    """Forked children skip the interpreter's finalisation (0.3 s a node) but not what a
    program may rely on at exit: non-daemon threads joined, atexit handlers, flushed
    output, and the exit status ``sys.exit`` gives (a message: 1)."""
    (tmp_path / 'exit_child.py').write_text(textwrap.dedent('''
        import atexit, sys, threading, time
        def main():
            atexit.register(lambda: print('atexit ran', flush=False))
            t = threading.Thread(target=lambda: (time.sleep(0.2), print('thread done')))
            t.start()
            sys.stdout.write('unflushed ')
            if sys.argv[1] == 'msg':
                sys.exit('bad thing')
            return int(sys.argv[1])
    '''))
    monkeypatch.setenv('PYTHONPATH', os.pathsep.join(
        [str(tmp_path)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    z = Zygote(['exit_child'])
    try:
        for arg, code in (('5', 5), ('msg', 1), ('0', 0)):
            p = z.spawn(['child', arg], dict(os.environ), entry='exit_child:main')
            out = p.stdout.read()
            assert p.wait(30.0) == code, out
            assert 'unflushed' in out and 'thread done' in out and 'atexit ran' in out, out
            assert ('bad thing' in out) == (arg == 'msg')
    finally:
        z.stop()


def test_a_reused_pid_never_carries_an_old_childs_exit(zygote, tmp_path):
    """The kernel hands pids out again (pid_max 32768 here; a protocol run wrapped within
    the hour): a child that got an exited one's pid must not look exited with its code
    (it was then left running, unsupervised, into the next missions)."""
    from fm_planner_bringup.zygote import ZygoteProcess
    old = zygote.spawn(['child', '5'], dict(os.environ), entry='zygote_child:main')
    assert old.wait(30.0) == 5
    live = zygote.spawn(['child', '0', 'wait'], dict(os.environ), entry='zygote_child:main')
    try:
        assert any('waiting' in live.stdout.readline() for _ in range(3))   # it is up
        # The live child as if the kernel had given it the old one's pid.
        twin = ZygoteProcess(zygote, live.rid, old.pid, live.stdout)
        assert twin.poll() is None and live.poll() is None
    finally:
        os.killpg(live.pid, signal.SIGTERM)
    assert live.wait(30.0) == -signal.SIGTERM


def test_a_child_forked_after_spawn_gave_up_is_killed(zygote, monkeypatch):
    """A fork that comes after spawn() timed out is killed at once, not left flying."""
    from fm_planner_bringup import zygote as zmod
    killed = []

    def kill(pid):
        killed.append(pid)
        os.kill(pid, signal.SIGKILL)
    monkeypatch.setattr(zmod, '_kill', kill)
    with pytest.raises(ZygoteError, match='did not fork within'):
        # No fork answers within 0 s (the request has only just been sent).
        zygote.spawn(['child', '0', 'wait'], dict(os.environ), entry='zygote_child:main',
                     timeout=0.0)
    assert _wait(lambda: killed, 30.0), 'the late child was not killed'
    assert _wait(lambda: not zygote._abandoned, 30.0)   # its exit report was swallowed
    assert zygote._exits == {}


def _wait(pred, timeout):
    import time
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.02)
    return pred()


def _sigint_ignored(pid: int) -> bool:
    """Whether process ``pid`` ignores SIGINT (its SigIgn mask in /proc)."""
    for line in open(f'/proc/{pid}/status'):
        if line.startswith('SigIgn:'):
            return bool(int(line.split()[1], 16) >> (signal.SIGINT - 1) & 1)
    raise AssertionError('no SigIgn line')


@pytest.mark.parametrize('ignored', [False, True])
def test_sigint_ends_a_child_as_it_ends_an_exec_d_python(zygote, tmp_path, ignored):
    """A child ends on SIGINT as an exec'd Python does, or ignores it as one does when
    its parent ignores SIGINT (then SIGTERM ends both)."""
    (tmp_path / 'run_child.py').write_text(
        'import sys; sys.path.insert(0, %r); import zygote_child; '
        'sys.argv[0] = "child"; sys.exit(zygote_child.main())' % str(tmp_path))
    before = signal.signal(signal.SIGINT, signal.SIG_IGN if ignored
                           else signal.default_int_handler)
    codes = []
    try:
        for forked in (True, False):
            if forked:
                p = zygote.spawn(['child', '0', 'wait'], dict(os.environ),
                                 entry='zygote_child:main')
            else:
                p = subprocess.Popen([sys.executable, str(tmp_path / 'run_child.py'), '0',
                                      'wait'], stdout=subprocess.PIPE, text=True,
                                     start_new_session=True)
            for line in p.stdout:
                if line.startswith('waiting'):
                    break
            assert p.poll() is None
            assert _sigint_ignored(p.pid) == ignored
            os.killpg(p.pid, signal.SIGTERM if ignored else signal.SIGINT)
            codes.append(p.wait(30.0))
            p.stdout.close()
    finally:
        signal.signal(signal.SIGINT, before)
    assert codes[0] == codes[1]
    assert codes[0] == (-signal.SIGTERM if ignored else -signal.SIGINT)


def test_a_dead_zygote_refuses_and_the_supervisor_starts_anew(zygote, tmp_path):
    zygote._proc.kill()
    zygote._proc.wait(10.0)
    with pytest.raises(ZygoteError):
        zygote.spawn(['child', '0'], dict(os.environ), entry='zygote_child:main', timeout=5.0)
    assert not zygote.alive
    script = tmp_path / 'hello.sh'
    script.write_text('#!/bin/sh\necho hello from exec\n')
    script.chmod(0o755)
    sup = Supervisor(tmp_path / 'logs', echo=None, zygote=zygote)
    proc = sup.start(ProcessSpec('hello', [str(script)], required=False))
    assert proc.wait(30.0) == 0
    assert sup.started_how() == {'hello': 'exec'}
    assert sup.stop_all()['hello'] == 0
    assert 'hello from exec' in (tmp_path / 'logs' / 'hello.log').read_text()


def test_supervisor_forks_a_node_console_script(zygote, tmp_path):
    from fm_planner_bringup.zygote import ZygoteProcess
    sup = Supervisor(tmp_path / 'logs', echo=None, zygote=zygote)
    proc = sup.start(ProcessSpec('vehicle', [str(executable(*NODES['vehicle'])), '--help'],
                                 required=False))
    assert isinstance(proc, ZygoteProcess)
    assert proc.wait(60.0) == 0
    assert sup.started_how() == {'vehicle': 'forked'}
    assert sup.stop_all()['vehicle'] == 0
    assert 'usage:' in (tmp_path / 'logs' / 'vehicle.log').read_text()


def _thread_starter(tmp_path, monkeypatch) -> str:
    """A module that starts a thread when imported (on PYTHONPATH); returns its name."""
    (tmp_path / 'starts_a_thread.py').write_text(textwrap.dedent('''
        import threading, time
        threading.Thread(target=time.sleep, args=(600,), daemon=True).start()
    '''))
    monkeypatch.setenv('PYTHONPATH', os.pathsep.join(
        [str(tmp_path)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    return 'starts_a_thread'


def test_the_preload_forks_with_only_lttngs_threads_and_refuses_others(tmp_path, monkeypatch):
    """The zygote forks with the benchmark's preload, rclpy included (lttng-ust's listener
    threads are the only ones it started: the zygote follows lttng-ust's fork protocol);
    a module that starts any other thread is refused, and spawns fail (the supervisor
    then execs)."""
    from fm_planner_bringup.zygote import LttngFork
    assert ZYGOTE_PRELOAD[0] == 'rclpy'
    z = Zygote(ZYGOTE_PRELOAD)
    try:
        p = z.spawn(['child'], dict(os.environ), entry='os:getpid', timeout=120.0)
        p.wait(60.0)
        assert z.alive and z.spawned == 1
    finally:
        z.stop()
    # What rclpy's extension links (tracetools): the zygote has to know its fork hooks.
    __import__('rclpy')
    path = LttngFork.loaded()
    if path is not None:
        LttngFork(path)
    z = Zygote(['rclpy', _thread_starter(tmp_path, monkeypatch)])
    try:
        with pytest.raises(ZygoteError):
            z.spawn(['child'], dict(os.environ), entry='os:getpid', timeout=120.0)
        assert z._proc.wait(60.0) == 3
    finally:
        z.stop()


def test_a_forked_child_runs_a_ros_node_that_talks_over_dds(tmp_path, monkeypatch):
    """rclpy imported in the zygote: a forked child starts its own context and DDS
    participant, and a publisher in it reaches a subscriber in this process. The child
    inherits the zygote's module map and frozen heap."""
    import rclpy
    import rclpy.executors
    from std_msgs.msg import String
    (tmp_path / 'talker_child.py').write_text(textwrap.dedent('''
        import gc, inspect, rclpy, time
        from std_msgs.msg import String
        def main():
            print('inherited', len(inspect.modulesbyfile) > 100, gc.get_freeze_count() > 1000,
                  flush=True)
            rclpy.init()
            node = rclpy.create_node('zygote_talker')
            pub = node.create_publisher(String, 'zygote_chatter', 10)
            deadline = time.monotonic() + 60.0
            while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
                rclpy.spin_once(node, timeout_sec=0.05)
            for i in range(50):
                pub.publish(String(data=f'hello {i}'))
                rclpy.spin_once(node, timeout_sec=0.02)
            node.destroy_node()
            rclpy.shutdown()
            return 0
    '''))
    monkeypatch.setenv('PYTHONPATH', os.pathsep.join(
        [str(tmp_path)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    got = []
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('zygote_listener', context=ctx)
    node.create_subscription(String, 'zygote_chatter', lambda m: got.append(m.data), 10)
    z = Zygote(['rclpy', 'std_msgs.msg', 'talker_child'])
    try:
        p = z.spawn(['child'], dict(os.environ), entry='talker_child:main', timeout=120.0)
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        deadline = time.monotonic() + 60.0
        while not got and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.1)
        out = p.stdout.read()
        assert p.wait(60.0) == 0, out
        assert got and got[0].startswith('hello')
        # The zygote's module map (rclpy's logger looks its callers up) and its frozen heap.
        assert 'inherited True True' in out
    finally:
        z.stop()
        node.destroy_node()
        rclpy.shutdown(context=ctx)


def test_children_start_with_the_messages_type_support_loaded(tmp_path, monkeypatch):
    """The zygote loads the preloaded interfaces' type support (it would cost every forked
    node's first entity of each type), still single-threaded."""
    (tmp_path / 'ts_child.py').write_text(textwrap.dedent('''
        from geometry_msgs.msg import PoseStamped
        from rcl_interfaces.srv import GetParameters
        from std_msgs.msg import Bool
        def main():
            print('loaded', type(PoseStamped)._TYPE_SUPPORT is not None,
                  type(GetParameters)._TYPE_SUPPORT is not None, flush=True)
            print('not preloaded', type(Bool)._TYPE_SUPPORT is None, flush=True)
            return 0
    '''))
    monkeypatch.setenv('PYTHONPATH', os.pathsep.join(
        [str(tmp_path)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    z = Zygote(['ts_child', 'geometry_msgs.msg', 'rcl_interfaces.srv'])
    try:
        p = z.spawn(['child'], dict(os.environ), entry='ts_child:main', timeout=120.0)
        out = p.stdout.read()
        assert p.wait(60.0) == 0
        assert 'loaded True True' in out and 'not preloaded True' in out
    finally:
        z.stop()
    assert {'rcl_interfaces.srv', 'type_description_interfaces.srv'} <= set(ZYGOTE_PRELOAD)


def test_a_worker_whose_zygote_refused_execs_without_starting_another(tmp_path, monkeypatch):
    """A zygote that died or refused to fork is not replaced for every mission (each new
    one would pay the imports again): the worker execs from then on."""
    import types
    from fm_planner_bringup import paper_benchmark as pb
    monkeypatch.setattr(pb, '_PER_WORKER', {})
    refused = Zygote([_thread_starter(tmp_path, monkeypatch)])
    try:
        assert refused._proc.wait(60.0) == 3
        pb._PER_WORKER['zygote'] = refused
        args = types.SimpleNamespace(fresh_processes=False)
        assert pb._zygote(args) is None and pb._zygote(args) is None
        assert pb._PER_WORKER['zygote'] is refused
    finally:
        refused.stop()
