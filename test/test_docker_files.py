"""Docker files can't be built here (no engine): lint what can be checked statically."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
import yaml

from fm_planner_ros.testing import executable

ROOT = Path(__file__).resolve().parents[1]
DOCKERFILES = [ROOT / 'docker' / 'Dockerfile', ROOT / 'docker' / 'Dockerfile.jetson']


def instructions(path: Path) -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) pairs with line continuations joined."""
    text = re.sub(r'\\\n', ' ', path.read_text())
    out = []
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith('#'):
            word, _, rest = line.partition(' ')
            out.append((word.upper(), rest.strip()))
    return out


@pytest.mark.parametrize('path', DOCKERFILES, ids=lambda p: p.name)
def test_dockerfile_is_pinned_and_copies_existing_files(path):
    ins = instructions(path)
    froms = [a for i, a in ins if i == 'FROM']
    assert froms, 'no FROM'
    for image in froms:
        assert ':' in image and not image.endswith(':latest'), f'unpinned base image {image}'
    for i, args in ins:
        if i == 'COPY':
            *sources, _dest = shlex.split(args)
            for src in sources:
                assert not src.startswith('--'), 'COPY flags are not used here'
                assert (ROOT / src).exists(), f'{path.name}: COPY source {src} does not exist'


@pytest.mark.parametrize('path', DOCKERFILES, ids=lambda p: p.name)
def test_dockerfile_command_is_an_installed_executable(path):
    cmd = [a for i, a in instructions(path) if i == 'CMD'][-1]
    argv = yaml.safe_load(cmd)  # exec form: a JSON list
    assert isinstance(argv, list) and argv[:1] == ['ros2']
    verb, pkg, target = argv[1], argv[2], argv[3]
    if verb == 'run':
        assert executable(pkg, target).exists()
    else:
        assert verb == 'launch'
        assert (ROOT / 'src' / pkg / 'launch' / target).is_file()
    entry = [a for i, a in instructions(path) if i == 'ENTRYPOINT'][-1]
    script = ROOT / 'docker' / Path(yaml.safe_load(entry)[0]).name
    assert script.is_file() and script.stat().st_mode & 0o111, 'entrypoint not executable'


def test_compose_runs_px4_and_the_stack():
    spec = yaml.safe_load((ROOT / 'docker' / 'compose.yaml').read_text())
    services = spec['services']
    assert {'px4', 'fm-planner'} <= set(services)
    px4 = services['px4']
    assert ':' in px4['image'] and not px4['image'].endswith(':latest')
    assert px4['network_mode'] == 'host' and services['fm-planner']['network_mode'] == 'host'
    stack = services['fm-planner']
    assert (ROOT / 'docker' / stack['build']['context'] / stack['build']['dockerfile']).is_file()
    verb, pkg, target = stack['command'][1:4]
    assert verb == 'launch' and (ROOT / 'src' / pkg / 'launch' / target).is_file()
