"""The N-C bond's pitch along the reaction path: the probe's sound over the path as Ogg Opus,
and its length and pitch at every tenth of the path, printed and written as CSV.

    python3 bond_pitch.py [--server HOST:PORT] [--scene hcn-hnc] [--probe nc-bond] [--seconds 4]
                          [--out DIR]
"""

import csv
import sys

import hvcast
from _common import arguments


def main() -> int:
    p = arguments(__doc__.splitlines()[0])
    p.add_argument("--probe", default="nc-bond")
    p.add_argument("--seconds", type=float, default=4.0)
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    with hvcast.Client(args.server) as client:
        track = client.audio(args.scene, args.out / f"{args.probe}.opus", probe=args.probe,
                             seconds=args.seconds)
    samples = track.pitch()
    with open(args.out / f"{args.probe}.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["scene_time", "length_bohr", "pitch_hz"])
        writer.writerows(samples)
    print(f"{track}: {args.out / (args.probe + '.opus')}")
    print(f"{'time':>5} {'length bohr':>11} {'pitch Hz':>9}")
    for target in [i / 10 for i in range(11)]:
        t, length, pitch = min(samples, key=lambda s: abs(s[0] - target))
        print(f"{t:>5.2f} {length:>11.3f} {pitch:>9.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
