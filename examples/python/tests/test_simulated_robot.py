"""simulated_robot.py must run its missions to the end without matplotlib (it then says it draws nothing)."""
import os
import subprocess
import sys

EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "simulated_robot.py")


def test_simulated_robot_runs_without_matplotlib(tmp_path):
    # A None entry in sys.modules makes `import matplotlib` raise ImportError, as if it were not installed.
    hide = (
        "import runpy, sys; sys.modules['matplotlib'] = None; "
        "sys.argv = ['simulated_robot.py', '--out', sys.argv[1]]; runpy.run_path(%r, run_name='__main__')" % EXAMPLE
    )
    out = subprocess.run([sys.executable, "-c", hide, str(tmp_path / "figures")], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    for line in ("completed", "turned back", "stuck", "the memory holds 8 records", "matplotlib is not installed"):
        assert line in out.stdout
    assert not (tmp_path / "figures").exists()
