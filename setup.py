"""Only a build step pyproject.toml cannot declare: the wheel carries the repository's examples/ folder as package
data under fdem/_examples, for `fdem examples DIR` (fdem/examples.py). Everything else is in pyproject.toml."""
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

SUFFIXES = (".toml", ".py", ".msh", ".geo", ".md")   # fdem/examples.py's SUFFIXES


class BuildPyWithExamples(build_py):
    def run(self):
        super().run()
        source = Path(__file__).resolve().parent / "examples"
        target = Path(self.build_lib) / "fdem" / "_examples"
        shutil.rmtree(target, ignore_errors=True)      # a reused build/ must not carry an example since removed
        for f in sorted(source.rglob("*")):
            if f.is_file() and f.suffix in SUFFIXES and "__pycache__" not in f.parts:
                out = target / f.relative_to(source)
                out.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(f, out)


setup(cmdclass={"build_py": BuildPyWithExamples})
