"""paper_benchmark --ray: missions as tasks on a Ray cluster (a local two-node cluster).

Ray's own multi-node test helper (``ray.cluster_utils.Cluster``) starts a head and a
second node as separate raylet processes on this machine, one CPU each: the two missions
must run one per node, each in a ROS domain of its own, and come back as rows of the
usual results file and tables. Needs ``ray`` (requirements-test.txt, which ``make test``
installs); skipped without it.
"""

from __future__ import annotations

import json

import pytest

ray = pytest.importorskip('ray', reason='ray is not installed (pip install -r '
                          'requirements-test.txt; `make test` does it)')

pytestmark = [pytest.mark.e2e, pytest.mark.slow, pytest.mark.timeout(600)]

OBJECT_STORE = 80 * 2**20      # [bytes] Ray's minimum is 75 MiB; rows are small


@pytest.fixture
def two_node_cluster():
    from ray.cluster_utils import Cluster
    cluster = Cluster(initialize_head=True,
                      head_node_args={'num_cpus': 1, 'object_store_memory': OBJECT_STORE,
                                      'include_dashboard': False})
    cluster.add_node(num_cpus=1, object_store_memory=OBJECT_STORE)
    cluster.wait_for_nodes()
    try:
        yield cluster
    finally:
        ray.shutdown()
        cluster.shutdown()


def test_paper_benchmark_flies_one_mission_per_ray_task(tmp_path, two_node_cluster):
    from fm_planner_bringup import paper_benchmark
    out = tmp_path / 'paper'
    rc = paper_benchmark.main(['--ray', two_node_cluster.address, '--lockstep',
                               '--obstacles', 'ground_truth', '--tables', 'table1',
                               '--trials', '1', '--random', '0', '--planners', 'visibility',
                               '--speed-factor', '20', '--timeout', '180',
                               '--out', str(out)])
    assert rc == 0
    rows = [json.loads(line) for line in (out / 'results.jsonl').read_text().splitlines()]
    assert sorted(r['scenario'] for r in rows) == ['s1', 's2']
    assert all(r['outcome'] == 'SUCCESS' for r in rows), [(r['outcome'], r['reason'])
                                                           for r in rows]
    # One CPU per node and one per mission: the two missions ran on the two nodes, at
    # once, each in its own domain.
    assert len({r['ray_node'] for r in rows}) == 2
    assert len({r['ros_domain'] for r in rows}) == 2
    md = (out / 'results.md').read_text()
    assert f'on the Ray cluster {two_node_cluster.address}' in md


def test_a_node_with_other_code_refuses_the_task(tmp_path):
    """A node whose checkout differs from the driver's flies nothing (pure: no cluster)."""
    from fm_planner_bringup import paper_benchmark as pb
    from fm_planner_bringup.ray_pool import fly_task
    cell = pb.Cell('table1', 'visibility', 's1', 20, 0)
    prov = {**pb.provenance([], tmp_path), 'commit': 'another-commit'}
    with pytest.raises(RuntimeError, match='build the same checkout on every node'):
        fly_task(cell, None, str(tmp_path), prov, str(tmp_path), None)
