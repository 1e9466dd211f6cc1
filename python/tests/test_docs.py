"""docs/python.md's code, run as written: every ```python block in order,
in one process, beside a lab (the platform loop on DOMAIN_DOCS, which the
doc's live part joins through $HX_DOMAIN) and a recording of it named
session.mcap (the doc's analysis); the PNGs the analysis saves exist and
are not blank."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from conftest import DOMAIN_DOCS, SOURCE, Launched


def python_blocks():
    text = open(os.path.join(SOURCE, "docs", "python.md"), encoding="utf-8").read()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_doc_has_its_parts():
    blocks = python_blocks()
    assert len(blocks) >= 3
    assert any("hx.Lab(" in b for b in blocks) and any("savefig" in b for b in blocks)


def test_the_docs_code_runs_and_saves_real_plots(tmp_path):
    subprocess.run(["fastdds", "shm", "clean"], capture_output=True)
    recorder = Launched("config/deploy/platform_demo.yaml", DOMAIN_DOCS, duration=6, record=tmp_path,
                        log=tmp_path / "record.log")
    assert recorder.wait(timeout=60) == 0, (tmp_path / "record.log").read_text()
    (files,) = [sorted(tmp_path.glob("*.mcap"))]
    assert len(files) == 1
    files[0].rename(tmp_path / "session.mcap")
    script = tmp_path / "doc.py"
    script.write_text("\n".join(python_blocks()))
    lab = Launched("config/deploy/platform_demo.yaml", DOMAIN_DOCS, log=tmp_path / "lab.log")
    try:
        env = dict(os.environ, HX_DOMAIN=str(DOMAIN_DOCS), MPLBACKEND="Agg")
        result = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True,
                                text=True, timeout=180)
    finally:
        lab.stop()
    assert result.returncode == 0, result.stdout + result.stderr
    assert "nan is not a finite number (nothing published)" in result.stdout
    import matplotlib.image
    for name in ("tensions.png", "loop_latency.png"):
        path = tmp_path / name
        assert path.exists(), name
        image = matplotlib.image.imread(path)[..., :3]
        assert image.shape[0] > 100 and image.shape[1] > 100, name
        white = (image > 0.98).all(axis=2)
        assert 0.01 < 1.0 - white.mean() < 0.9, f"{name}: {1.0 - white.mean():.3f} of the pixels drawn"
        assert len(np.unique(image.reshape(-1, 3), axis=0)) > 20, f"{name}: too few colours"
