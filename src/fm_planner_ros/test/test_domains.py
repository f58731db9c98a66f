"""ROS domain claims: one graph per domain on a host, in the range safe on Linux."""

from __future__ import annotations

import subprocess
import sys

from fm_planner_ros.runtime import TEST_DOMAINS, TOOL_DOMAINS, claim_ros_domain


def test_claims_are_exclusive_within_and_across_processes():
    lo, hi = TOOL_DOMAINS
    mine = {claim_ros_domain(lo, hi) for _ in range(3)}
    assert len(mine) == 3 and all(lo <= d <= hi for d in mine)
    # Another process never gets one of ours while we hold them.
    code = ('from fm_planner_ros.runtime import claim_ros_domain as c; '
            f'print(sorted(c({lo}, {hi}) for _ in range(5)))')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         check=True).stdout
    theirs = set(eval(out))  # noqa: S307 - our own output
    assert len(theirs) == 5 and not theirs & mine


def test_domains_stay_below_the_ephemeral_port_range():
    # Fast DDS: 7400 + 250 x domain + 10 + 2 x participant; Linux's ephemeral ports start
    # at 32768, which domain 102 already reaches.
    for lo, hi in (TEST_DOMAINS, TOOL_DOMAINS):
        assert 0 < lo <= hi <= 101
    assert TEST_DOMAINS[1] < TOOL_DOMAINS[0]



def test_scheduling_names_the_thread_policy():
    """``scheduling()`` says what a thread really got (a machine without CAP_SYS_NICE
    keeps the default silently): threads that ask for nothing and for SCHED_RR 3."""
    import os
    import threading
    from fm_planner_ros.runtime import scheduling, set_niceness
    got = {}

    def body(rt):
        set_niceness(None, rt)
        got[rt] = (scheduling(), os.sched_getscheduler(0) == os.SCHED_RR)

    for rt in (0, 3):
        t = threading.Thread(target=body, args=(rt,))
        t.start()
        t.join()
    assert got[0][0].startswith('nice '), got
    # Real time where the machine grants it, else the default, and said either way.
    assert got[3][0] == ('SCHED_RR 3' if got[3][1] else got[0][0]), got
    # The caller's own thread is untouched (the policy is per thread on Linux).
    assert scheduling().startswith('nice '), scheduling()


def test_free_udp_ports_are_never_handed_out_twice():
    """Send and listen ports of one link come from two calls: they must differ even when
    the kernel offers the port it just freed again."""
    from fm_planner_ros.runtime import free_udp_port
    ports = [free_udp_port() for _ in range(200)]
    assert len(set(ports)) == len(ports)
