"""Provenance of result files: which code made them (pure; git only)."""

from __future__ import annotations

import hashlib
import subprocess
from pathlib import Path


def git_commit(repo: Path, exclude: Path | None = None) -> str:
    """HEAD of the git checkout holding ``repo``, with ``-dirty.<8 hex>`` (a hash of the
    uncommitted diff of tracked files) when it has changes; ``'unknown'`` outside git.

    ``exclude``: a path whose changes do not count (the benchmark's own output folder,
    which a run rewrites). Untracked files do not count either.
    """
    def git(*a) -> str:
        return subprocess.run(['git', '-C', str(repo), *a], check=True, capture_output=True,
                              text=True).stdout.strip()
    try:
        sha = git('rev-parse', 'HEAD')
        top = Path(git('rev-parse', '--show-toplevel')).resolve()
        spec = ['--', str(top)]
        if exclude is not None and Path(exclude).resolve().is_relative_to(top):
            spec.append(f':(exclude){Path(exclude).resolve()}')
        diff = git('diff', 'HEAD', '--no-ext-diff', '--binary', *spec)
    except (OSError, subprocess.CalledProcessError):
        return 'unknown'
    if not diff:
        return sha
    return f'{sha}-dirty.{hashlib.sha256(diff.encode()).hexdigest()[:8]}'
