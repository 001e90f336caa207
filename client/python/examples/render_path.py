"""Renders a scene's reaction path to a folder of JPEGs and an animated GIF (Pillow), and an MP4
where ffmpeg is installed.

    python3 render_path.py [--server HOST:PORT] [--scene hcn-hnc] [--frames 24] [--size 320x240]
                           [--orbit 90] [--out DIR]
"""

import shutil
import subprocess
import sys

import hvcast
from _common import arguments


def main() -> int:
    p = arguments(__doc__.splitlines()[0])
    p.add_argument("--frames", type=int, default=24)
    p.add_argument("--size", default="320x240")
    p.add_argument("--orbit", type=float, default=90.0, help="degrees turned over the path")
    args = p.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    args.out.mkdir(parents=True, exist_ok=True)
    paths = []
    with hvcast.Client(args.server) as client:
        frames = client.sweep(args.scene, frames=args.frames, size=(width, height),
                              camera=hvcast.orbit(20, 15), orbit_deg=args.orbit)
        for i, frame in enumerate(frames):
            paths.append(frame.save(args.out / f"frame_{i:03d}.jpg"))
    print(f"{len(paths)} frames in {args.out}/")
    try:
        from PIL import Image
    except ImportError:
        print("no Pillow: no GIF")
    else:
        images = [Image.open(p) for p in paths]
        gif = args.out / "path.gif"
        images[0].save(gif, save_all=True, append_images=images[1:], duration=80, loop=0)
        print(f"animated GIF: {gif}")
    if shutil.which("ffmpeg"):
        mp4 = args.out / "path.mp4"
        subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-framerate", "12", "-i",
                        str(args.out / "frame_%03d.jpg"), "-pix_fmt", "yuv420p", str(mp4)], check=True)
        print(f"MP4: {mp4}")
    else:
        print("no ffmpeg on PATH: no MP4")
    return 0


if __name__ == "__main__":
    sys.exit(main())
