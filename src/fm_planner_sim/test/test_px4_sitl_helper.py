"""fm_planner_sim.px4_sitl without PX4: where it is found, the runnable view, instances."""

import os
import socket

import pytest

from fm_planner_sim import px4_sitl


def _fake_sitl(root, flattened=True):
    (root / 'bin').mkdir(parents=True)
    (root / 'etc').mkdir()
    (root / 'run-sih.sh').write_text('#!/bin/sh\n')
    px4 = root / 'bin' / 'px4'
    px4.write_text('#!/bin/sh\necho "$0"\n')
    px4.chmod(0o755)
    (root / 'bin' / 'px4-alias.sh').write_text('')
    for cmd in ('px4-param', 'px4-commander'):
        if flattened:
            (root / 'bin' / cmd).write_text('px4')      # a copy that lost its symlinks
        else:
            (root / 'bin' / cmd).symlink_to('px4')
    return root


def test_found_only_through_the_environment(tmp_path, monkeypatch):
    monkeypatch.delenv(px4_sitl.ENV, raising=False)
    assert px4_sitl.sitl_folder() is None
    assert 'set FMP_PX4_SITL' in px4_sitl.unavailable_reason()
    monkeypatch.setenv(px4_sitl.ENV, str(tmp_path))
    assert px4_sitl.sitl_folder() is None and 'holds no run-sih.sh' in \
        px4_sitl.unavailable_reason()
    _fake_sitl(tmp_path / 'sitl')
    monkeypatch.setenv(px4_sitl.ENV, str(tmp_path / 'sitl'))
    assert px4_sitl.sitl_folder() == (tmp_path / 'sitl').resolve()
    assert px4_sitl.unavailable_reason() == ''


def test_runnable_view_relinks_flattened_commands(tmp_path):
    src = _fake_sitl(tmp_path / 'src')
    view = px4_sitl.runnable_view(src, tmp_path / 'work')
    assert view != src
    assert (view / 'run-sih.sh').resolve() == (src / 'run-sih.sh').resolve()
    assert (view / 'etc').resolve() == (src / 'etc').resolve()
    param = view / 'bin' / 'px4-param'
    assert param.is_symlink() and os.readlink(param) == 'px4'
    assert os.access(param, os.X_OK)
    assert not (src / 'bin' / 'px4-param').is_symlink()            # the original untouched
    good = _fake_sitl(tmp_path / 'good', flattened=False)
    assert px4_sitl.runnable_view(good, tmp_path / 'work2') == good


def test_instance_claims_skip_locked_and_busy_instances():
    a = px4_sitl._InstanceClaim()
    try:
        b = px4_sitl._InstanceClaim()
        try:
            assert a.instance != b.instance
        finally:
            b.release()
        # A port of an instance in use by someone else (another PX4): not claimed.
        free = next(i for i in px4_sitl.INSTANCES if i != a.instance)
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            try:
                s.bind(('0.0.0.0', px4_sitl.instance_ports(free)[1]))
            except OSError:
                pytest.skip('that port is in use already')
            with pytest.raises(RuntimeError):
                px4_sitl._InstanceClaim(preferred=free)
        with pytest.raises(RuntimeError):
            px4_sitl._InstanceClaim(preferred=a.instance)               # locked by us
    finally:
        a.release()
