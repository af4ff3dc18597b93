"""Ctrl-C during a solve: the CLI stops the Rust solver, prints the best tour so far and exits with 130."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import pytest

from racingline.tspn import read_instance

from conftest import MENNELL, assert_feasible

BIG = MENNELL / "bonus1000.cetsp"


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
def test_sigint_returns_the_best_tour_so_far():
    # `cih` on 1001 regions runs for tens of seconds without a time limit.
    p = subprocess.Popen(
        [sys.executable, "-m", "racingline", "-v", "tspn", "solve", str(BIG), "--algorithm", "cih", "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        # A shell without job control starts background jobs with SIGINT ignored; restore the default so the
        # child's Python installs its KeyboardInterrupt handler.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        line = p.stderr.readline()  # "racingline: solving bonus1000 ...": the solve has started
        assert "solving bonus1000" in line, line
        time.sleep(0.5)
        sent = time.perf_counter()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert time.perf_counter() - sent < 10, "the solver did not stop promptly"
    assert p.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    obj = json.loads(out)
    inst = read_instance(BIG)
    assert obj["seconds"] < 30
    assert_feasible([r.to_dict() for r in inst.regions], obj["order"], obj["points"], obj["length"])
