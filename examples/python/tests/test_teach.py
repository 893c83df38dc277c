"""teach.py must walk the method to its end without matplotlib (it then says it draws nothing)."""
import os
import subprocess
import sys

TEACH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "teach.py")


def test_teach_runs_without_matplotlib(tmp_path):
    # A None entry in sys.modules makes `import matplotlib` raise ImportError, as if it were not installed.
    hide = ("import runpy, sys; sys.modules['matplotlib'] = None; sys.argv = ['teach.py', '--out', sys.argv[1]]; "
            "runpy.run_path(%r, run_name='__main__')" % TEACH)
    out = subprocess.run([sys.executable, "-c", hide, str(tmp_path / "figures")], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    for step in ("1. A simulated encounter", "5. Recall", "7. Probe", "8. Drive on", "matplotlib is not installed"):
        assert step in out.stdout
    assert out.stdout.rstrip().endswith("done")
    assert not (tmp_path / "figures").exists()
