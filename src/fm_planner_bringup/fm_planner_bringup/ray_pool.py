"""Missions on a Ray cluster: one Ray task per mission, each in a ROS domain of its own.

``paper_benchmark --ray ADDRESS`` hands its cells here instead of to the local process
pool. A task runs one complete mission (``paper_benchmark.fly``: every node a process on
the Ray node that runs the task) and returns its result row; the driver writes the rows
to ``results.jsonl`` as they arrive, so an interrupted run resumes as before.

What every node of the cluster needs (see docs/benchmarks.md, "On a Ray cluster"):
the same checkout at the same path, built (``scripts/build.sh``), and ``ray start`` run
from a shell where ``scripts/env.sh`` was sourced (the tasks inherit the raylet's
environment: the ROS libraries and the workspace). A task checks that its node runs the
driver's commit and model, and refuses otherwise: rows of mixed code never share a table.
Random scenario files the driver wrote are sent with the task and written where the node
lacks them (no shared file system is assumed). Run directories (plots, MCAPs) stay on
the node that flew them.

``ray`` is a test/benchmark dependency (``requirements-test.txt``), imported only here.
"""

from __future__ import annotations

import os
import socket
from pathlib import Path


def _import_ray():
    try:
        import ray
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise SystemExit('paper_benchmark --ray needs the ray package: pip install -r '
                         'requirements-test.txt (or pip install ray)') from exc
    return ray


def fly_task(cell, args, out: str, prov: dict, root: str, scenario_text: str | None) -> dict:
    """Body of one Ray task: fly ``cell`` in a freshly claimed ROS domain on this node.

    ``root``: the driver's working directory (relative ``--out`` and scenario paths are
    relative to it; every node is expected to hold the checkout at the same path).
    """
    from fm_planner_ros.runtime import claim_ros_domain, release_ros_domain
    from . import paper_benchmark as pb
    if os.path.isdir(root):
        os.chdir(root)
    out_p = Path(out)
    here = pb.provenance([], out_p)
    for key in ('commit', 'model_sha256'):
        if here[key] != prov[key]:
            raise RuntimeError(f'Ray node {socket.gethostname()} runs {key} {here[key]}, '
                               f'the driver {prov[key]}: build the same checkout on every '
                               'node')
    if scenario_text is not None and not Path(cell.scenario).exists():
        Path(cell.scenario).parent.mkdir(parents=True, exist_ok=True)
        Path(cell.scenario).write_text(scenario_text)
    # A Ray worker process runs many tasks, one at a time: the domain is the task's, not
    # the process's (a worker never inherits the previous task's graph).
    os.environ.pop('ROS_DOMAIN_ID', None)
    dom = claim_ros_domain()
    os.environ['ROS_DOMAIN_ID'] = str(dom)
    try:
        row = pb.fly(cell, args, out_p, prov)
    finally:
        os.environ.pop('ROS_DOMAIN_ID', None)
        release_ros_domain(dom)
    import ray
    row.update(ray_node=ray.get_runtime_context().get_node_id(),
               host=socket.gethostname(), ros_domain=dom)
    return row


def ray_fly_all(cells: list, args, out: Path, prov: dict):
    """Fly ``cells`` as Ray tasks on the cluster at ``args.ray``; yields
    ``(cell, row)`` as each task ends. Ctrl-C cancels the tasks not yet finished."""
    ray = _import_ray()
    if not ray.is_initialized():
        ray.init(address=args.ray, log_to_driver=False)
    remote = ray.remote(num_cpus=args.ray_cpus, max_retries=0)(fly_task)
    root = os.getcwd()
    futures = {}
    for c in cells:
        p = Path(c.scenario)
        text = p.read_text() if p.suffix in ('.yaml', '.yml') and p.is_file() else None
        futures[remote.remote(c, args, str(out), prov, root, text)] = c
    pending = list(futures)
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield futures[ref], ray.get(ref)
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
