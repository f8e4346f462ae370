"""docs/python.md's worked example, run as written: its block after the
`<!-- example -->` marker, in a folder where `data` is the repository's."""

import os
import re
import runpy

SOURCE = os.environ["MFSTUDY_SOURCE_DIR"]


def test_the_worked_example_runs_as_written(tmp_path, monkeypatch, capsys):
    with open(os.path.join(SOURCE, "docs", "python.md")) as f:
        doc = f.read()
    block = re.search(r"<!-- example -->\n```python\n(.*?)```", doc, re.S)
    assert block, "docs/python.md has no example block"
    (tmp_path / "data").symlink_to(os.path.join(SOURCE, "data"))
    (tmp_path / "example.py").write_text(block.group(1))
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(tmp_path / "example.py"), run_name="__main__")
    assert (tmp_path / "out" / "k_sweep" / "results.json").exists()
    assert "steady_tau_norm_Nm" in capsys.readouterr().out
