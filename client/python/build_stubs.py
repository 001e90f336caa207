"""Makes the hvcast package importable: the package's own modules beside the Python modules that
protoc and grpc_python_plugin generate from the project's proto files (hvcast/v1/*_pb2*.py).

    python3 build_stubs.py --out DIR [--proto DIR]

writes DIR/hvcast/ (the CMake build puts it in BUILD/python; setup.py in its build folder).
The proto folder defaults to ../../proto beside this file, or $HVCAST_PROTO_DIR.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
PROTOS = ("hvcast/v1/scene.proto", "hvcast/v1/series.proto", "hvcast/v1/service.proto")


def find_proto_dir(explicit: str | None) -> Path:
    candidates = [explicit, os.environ.get("HVCAST_PROTO_DIR"), str(HERE.parent.parent / "proto")]
    for c in candidates:
        if c and (Path(c) / PROTOS[0]).is_file():
            return Path(c)
    raise SystemExit(
        "build_stubs.py: no proto folder holding hvcast/v1/scene.proto (tried "
        + ", ".join(c for c in candidates if c)
        + "); pass --proto DIR or set HVCAST_PROTO_DIR"
    )


def generate(out: Path, proto_dir: Path) -> None:
    for tool in ("protoc", "grpc_python_plugin"):
        if shutil.which(tool) is None:
            raise SystemExit(
                f"build_stubs.py: {tool} is not on PATH (Debian: protobuf-compiler, "
                "protobuf-compiler-grpc)"
            )
    package = out / "hvcast"
    package.mkdir(parents=True, exist_ok=True)
    for source in (HERE / "hvcast").iterdir():
        if source.suffix in (".py", ".typed"):
            shutil.copy2(source, package / source.name)
    (package / "v1").mkdir(exist_ok=True)
    (package / "v1" / "__init__.py").write_text('"""Generated from proto/hvcast/v1."""\n')
    command = [
        "protoc",
        f"-I{proto_dir}",
        f"--python_out={out}",
        f"--grpc_python_out={out}",
        f"--plugin=protoc-gen-grpc_python={shutil.which('grpc_python_plugin')}",
        *PROTOS,
    ]
    subprocess.run(command, check=True)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="folder that receives hvcast/")
    parser.add_argument("--proto", help="the project's proto folder")
    args = parser.parse_args(argv)
    generate(Path(args.out), find_proto_dir(args.proto))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
