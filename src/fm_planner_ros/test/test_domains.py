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
