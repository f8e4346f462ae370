"""The package installed by `cmake --install BUILD --component python`
imports from its prefix alone and reads a study."""

import os
import subprocess
import sys

SOURCE = os.environ["MFSTUDY_SOURCE_DIR"]
BUILD = os.environ["MFSTUDY_BUILD_DIR"]


def test_the_installed_package_imports_from_its_prefix(tmp_path):
    subprocess.run(["cmake", "--install", BUILD, "--component", "python",
                    "--prefix", str(tmp_path)], check=True,
                   stdout=subprocess.DEVNULL)
    version = "python%d.%d" % sys.version_info[:2]
    site = tmp_path / "lib" / version / "dist-packages"
    assert (site / "mfstudy" / "__init__.py").exists()
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run(
        [sys.executable, "-c",
         "import mfstudy; print(mfstudy.__file__); "
         "print(mfstudy.load_study(%r).name)"
         % os.path.join(SOURCE, "data", "studies", "paper.json")],
        env=env, check=True, capture_output=True, text=True).stdout.split()
    assert out[0].startswith(str(site))
    assert out[1] == "paper"
