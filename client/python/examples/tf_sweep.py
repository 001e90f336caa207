"""A batch sweep over transfer-function settings: the scene loaded once per shell thickness and
band count, one frame each, written as JPEGs and a contact sheet (Pillow), then unloaded.

    python3 tf_sweep.py [--server HOST:PORT] [--scene hcn-hnc] [--time 0.5] [--out DIR]
"""

import itertools
import sys

import hvcast
from _common import arguments

SHELLS_BOHR = (0.5, 1.0, 2.0)
BANDS = (0, 3)


def main() -> int:
    p = arguments(__doc__.splitlines()[0])
    p.add_argument("--time", type=float, default=0.5)
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    with hvcast.Client(args.server) as client:
        base = client.describe(args.scene).spec
        for shell, bands in itertools.product(SHELLS_BOHR, BANDS):
            spec = type(base)()
            spec.CopyFrom(base)
            spec.name = f"{args.scene}-shell{round(shell * 10):02d}-bands{bands}"  # shell in 0.1 bohr
            for node in spec.nodes:
                if node.HasField("transfer_function"):
                    node.transfer_function.shell_thickness_bohr = shell
                    node.transfer_function.band_count = bands
            client.load_scene(scene=spec, replace=True)
            try:
                frame = client.frame(spec.name, time=args.time, size=(240, 180),
                                     camera=hvcast.orbit(20, 15),
                                     effects={"isosurface_highlight": bands > 0})
            finally:
                client.unload_scene(spec.name)
            path = frame.save(args.out / f"{spec.name}.jpg")
            rows.append((shell, bands, frame, path))
    print(f"{'shell bohr':>10} {'bands':>5} {'render ms':>9}  file")
    for shell, bands, frame, path in rows:
        print(f"{shell:>10} {bands:>5} {frame.render_ms:>9.1f}  {path}")
    try:
        from PIL import Image
    except ImportError:
        return 0
    sheet = Image.new("RGB", (240 * len(BANDS), 180 * len(SHELLS_BOHR)))
    for i, (_, _, frame, _) in enumerate(rows):
        sheet.paste(frame.image(), ((i % len(BANDS)) * 240, (i // len(BANDS)) * 180))
    sheet.save(args.out / "tf_sweep.jpg")
    print(f"contact sheet: {args.out / 'tf_sweep.jpg'} (rows: shell thickness; columns: bands)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
