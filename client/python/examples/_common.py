"""What the examples share: the server's address (--server, else $HVCAST_SERVER, else
127.0.0.1:50051) and an output folder."""

import argparse
import os
from pathlib import Path


def arguments(description: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--server", default=os.environ.get("HVCAST_SERVER", "127.0.0.1:50051"))
    p.add_argument("--scene", default="hcn-hnc")
    p.add_argument("--out", type=Path, default=Path("hvcast-out"))
    return p
