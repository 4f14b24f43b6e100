"""The Python package against the CLI: the same digest, tables as arrays, errors by key."""

import numpy as np
import pytest

import mps

# The README's digest of `mps run dam_break_dry`.
README_DIGEST = "00cffa495d12f0c1"


def test_run_gives_the_readmes_digest_and_its_tables():
    r = mps.run("dam_break_dry")
    assert r.digest == README_DIGEST
    assert r.summary["steps"] == 1134
    front = r.front
    t = np.asarray(front["t_s"])
    assert t[0] == 0.0 and abs(t[-1] - 0.28) < 1e-3
    z = np.asarray(front["Z_over_L"])
    assert z[0] == 1.0 and z[-1] > 3.0, "the front moves out"
    assert r.probes is None
    assert [s.step for s in r.snapshots][-1] == 1134, "the final state is a snapshot"
    last = r.snapshots[-1]
    assert last.x.shape == last.p.shape == (3032,)
    assert np.all(np.isfinite(last.p))


def test_overrides_and_the_solver_step_the_same_bits_as_the_cli(tmp_path):
    r = mps.run("dam_break_dry", l0=0.01, end_time=0.02, model__source="density",
                set={"model.gradient_correction": False}, out=str(tmp_path / "o"))
    assert (tmp_path / "o" / "summary.json").is_file()
    assert r.summary["parameters"]["model"]["source"] == "density"
    s = mps.Solver("dam_break_dry", l0=0.01, model__source="density",
                   model__gradient_correction=False)
    n = r.summary["steps"]
    iters = np.concatenate([s.step(n // 2), s.step(n - n // 2)])
    assert len(iters) == n and s.steps == n
    assert s.digest == r.digest, "stepping in pieces gives the run's bits"
    assert s.x.shape == s.kind.shape and s.p.dtype == np.float64


def test_bad_input_is_a_case_error_naming_the_key():
    with pytest.raises(mps.CaseError, match="model.beta"):
        mps.run("dam_break_dry", model__beta=5.0)
    with pytest.raises(ValueError, match="no_such_case"):
        mps.Solver("no_such_case")
    assert "zhou_1999" in mps.cases()
