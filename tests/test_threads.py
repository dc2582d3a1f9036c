"""The numerical core runs its BLAS single-threaded unless told otherwise (issue 7)."""

import json
import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.unit

_PROBE = ("import json, threadpoolctl, scaledskin.solve.linalg; "
          "print(json.dumps([i['num_threads'] for i in threadpoolctl.threadpool_info() "
          "if i['user_api'] == 'blas']))")


def _blas_threads(value):
    env = {k: v for k, v in os.environ.items() if k != "SCALEDSKIN_BLAS_THREADS"}
    if value is not None:
        env["SCALEDSKIN_BLAS_THREADS"] = value
    out = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                         text=True, timeout=120)
    return out


def test_blas_is_single_threaded_by_default():
    out = _blas_threads(None)
    assert out.returncode == 0, out.stderr
    threads = json.loads(out.stdout)
    assert threads and set(threads) == {1}  # numpy/scipy link a BLAS; every one limited


def test_the_environment_sets_the_blas_threads():
    out = _blas_threads("2")
    assert out.returncode == 0, out.stderr
    assert set(json.loads(out.stdout)) == {2}


def test_a_bad_setting_is_a_clear_error():
    out = _blas_threads("many")
    assert out.returncode != 0
    assert "SCALEDSKIN_BLAS_THREADS" in out.stderr and "whole number" in out.stderr


def test_set_blas_threads_zero_gives_the_libraries_their_own_setting_back():
    code = ("import json, threadpoolctl, scaledskin; "
            "n = lambda: sorted({i['num_threads'] for i in threadpoolctl.threadpool_info() "
            "if i['user_api'] == 'blas'}); a = n(); scaledskin.set_blas_threads(0); b = n(); "
            "scaledskin.set_blas_threads(1); print(json.dumps([a, b, n()]))")
    env = {k: v for k, v in os.environ.items() if k != "SCALEDSKIN_BLAS_THREADS"}
    env["OPENBLAS_NUM_THREADS"] = "2"  # the libraries' own setting, whatever the machine
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == [[1], [2], [1]]
