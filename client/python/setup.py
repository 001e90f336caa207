"""pip install client/python: the package with its gRPC modules generated at build time."""

import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

sys.path.insert(0, str(Path(__file__).resolve().parent))
import build_stubs  # noqa: E402


class BuildWithStubs(build_py):
    """Copies the package and generates hvcast/v1 from the project's proto files."""

    def run(self):
        build_stubs.generate(Path(self.build_lib), build_stubs.find_proto_dir(None))


setup(cmdclass={"build_py": BuildWithStubs})
