#!/usr/bin/python3
"""Particle curtain of the shock-curtain scene as a LIGGGHTS data file (atom_style granular).

usage: make_curtain.py --parcels N --out FILE [--seed S]
                       [--x0 0.0 --width 0.024 --height 0.2 --diameter 0.0009 --density 2460
                        --nz 1447 --alpha-bottom 0.24 --alpha-top 0.58 --g 9.81]
                       [--box XLO XHI YLO YHI ZLO ZHI]

The curtain is a free-falling sheet issued from a slot at y = height (docs/validation/curtain_profiles.md):
mass flux alpha_p*v is constant along y, v(y)^2 = v_top^2 + 2 g (height - y), and
alpha_p(top)/alpha_p(bottom) = v_bottom/v_top fixes v_top = sqrt(2 g H / (ratio^2 - 1)).
The N parcels (discs of diameter d in the x-y plane, z = 0) are placed with a parcel density per
unit area proportional to alpha_p(y): stratified inverse-CDF sampling in y, uniform x, overlap
rejection with a cell list, and, where the plane is too crowded for random sequential addition,
a deterministic push-apart relaxation. Each parcel gets the velocity (0, -v(y), 0).
Same seed and same numpy version => byte-identical file. SI units.
"""
import argparse
import math
import sys

import numpy as np

# Random sequential addition of equal discs jams at an area fraction of about 0.547; above it the
# generator needs the relaxation pass, and above PEAK_AREA_FRACTION_LIMIT it gives up (random
# jamming of equal discs is about 0.84; leave a margin so relaxation converges quickly).
RSA_JAMMING_AREA_FRACTION = 0.547
PEAK_AREA_FRACTION_LIMIT = 0.78
MEAN_AREA_FRACTION_LIMIT = 0.6
CANDIDATES_PER_PARCEL = 24
MAX_RELAX_ITERATIONS = 20000
GAP = 1e-6  # relative clearance the relaxation leaves between discs (distance >= d*(1+GAP))


class CurtainError(Exception):
    """Bad input or an impossible curtain; the message says which."""


# ---- profiles ------------------------------------------------------------------------------------

class FreeFallProfile:
    """alpha_p(y) and v(y) (downward speed, > 0) of a sheet falling from a slot at y = height."""

    def __init__(self, height, alpha_bottom, alpha_top, g):
        if not (0.0 < alpha_bottom < alpha_top < 1.0):
            raise CurtainError(
                f"--alpha-bottom {alpha_bottom} / --alpha-top {alpha_top}: need "
                "0 < alpha_bottom < alpha_top < 1 (a free-falling sheet thins as it accelerates)")
        if not g > 0.0:
            raise CurtainError(f"--g {g}: must be > 0")
        if not height > 0.0:
            raise CurtainError(f"--height {height}: must be > 0")
        self.height = height
        self.alpha_bottom = alpha_bottom
        self.alpha_top = alpha_top
        self.g = g
        ratio = alpha_top / alpha_bottom
        self.v_top = math.sqrt(2.0 * g * height / (ratio * ratio - 1.0))
        self.v_bottom = ratio * self.v_top

    def speed(self, y):
        """Downward speed at height y: sqrt(v_top^2 + 2 g (H - y))."""
        return np.sqrt(self.v_top ** 2 + 2.0 * self.g * (self.height - np.asarray(y, float)))

    def alpha(self, y):
        """Particle volume fraction: constant flux alpha*v = alpha_top*v_top."""
        return self.alpha_top * self.v_top / self.speed(y)

    def alpha_integral(self, y_a, y_b):
        """Integral of alpha_p dy from y_a to y_b (closed form)."""
        return self.alpha_top * self.v_top * (self.speed(y_a) - self.speed(y_b)) / self.g

    def y_from_cumulative(self, y_a, y_b, u):
        """Inverse CDF of alpha_p on [y_a, y_b], measured from y_a: u in [0, 1] -> y."""
        v_a, v_b = self.speed(y_a), self.speed(y_b)
        v = v_a - np.asarray(u, float) * (v_a - v_b)  # speed falls linearly with the CDF
        return self.height - (v * v - self.v_top ** 2) / (2.0 * self.g)


def profile_parcel_count(profile, width, diameter, nz):
    """N that realises alpha_p(y) exactly over [0, H] with n_z real particles per parcel per m."""
    v_p = math.pi * diameter ** 3 / 6.0
    return float(profile.alpha_integral(0.0, profile.height)) * width / (nz * v_p)


# ---- placement -----------------------------------------------------------------------------------

def _overlapping_pairs(pos, diameter, lo, hi):
    """All pairs (i < j) with centre distance < diameter, by a vectorised cell list of cell
    size `diameter` (a closer pair is always in the same or a neighbouring cell)."""
    n = len(pos)
    ncx = max(1, int(math.floor((hi[0] - lo[0]) / diameter)) + 1)
    ncy = max(1, int(math.floor((hi[1] - lo[1]) / diameter)) + 1)
    cx = np.clip(((pos[:, 0] - lo[0]) / diameter).astype(np.int64), 0, ncx - 1)
    cy = np.clip(((pos[:, 1] - lo[1]) / diameter).astype(np.int64), 0, ncy - 1)
    key = cy * ncx + cx
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    ncell = ncx * ncy
    start = np.searchsorted(sorted_key, np.arange(ncell), side="left")
    end = np.searchsorted(sorted_key, np.arange(ncell), side="right")
    occupancy = int((end - start).max()) if n else 0
    pairs_i, pairs_j = [], []
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            nx_, ny_ = cx + dx, cy + dy
            ok = (nx_ >= 0) & (nx_ < ncx) & (ny_ >= 0) & (ny_ < ncy)
            idx = np.nonzero(ok)[0]
            nkey = ny_[idx] * ncx + nx_[idx]
            s, e = start[nkey], end[nkey]
            for k in range(occupancy):
                has = s + k < e
                i = idx[has]
                j = order[s[has] + k]
                keep = i < j
                pairs_i.append(i[keep])
                pairs_j.append(j[keep])
    i = np.concatenate(pairs_i) if pairs_i else np.zeros(0, np.int64)
    j = np.concatenate(pairs_j) if pairs_j else np.zeros(0, np.int64)
    delta = pos[j] - pos[i]
    dist2 = np.einsum("ij,ij->i", delta, delta)
    close = dist2 < diameter * diameter
    return i[close], j[close], delta[close], np.sqrt(dist2[close])


def _relax(pos, diameter, lo, hi, rng):
    """Push overlapping discs apart (each pair by half its overlap, clamped to the allowed
    centre box) until no centre distance is below the diameter. Returns iterations used."""
    target = diameter * (1.0 + GAP)
    detect = diameter * (1.0 + 0.5 * GAP)  # final clearance >= d*GAP/2 survives rounding
    for it in range(MAX_RELAX_ITERATIONS):
        i, j, delta, dist = _overlapping_pairs(pos, detect, lo, hi)
        if len(i) == 0:
            return it
        tiny = dist < 1e-12 * diameter
        if tiny.any():  # coincident centres: separate along a random direction
            ang = rng.uniform(0.0, 2.0 * math.pi, int(tiny.sum()))
            delta[tiny] = np.stack([np.cos(ang), np.sin(ang)], axis=1) * 1e-12 * diameter
            dist[tiny] = 1e-12 * diameter
        push = (0.5 * (target - dist) / dist)[:, None] * delta
        move = np.zeros_like(pos)
        np.add.at(move, j, push)
        np.add.at(move, i, -push)
        # several simultaneous contacts: damp so clusters do not oscillate
        count = np.bincount(np.concatenate([i, j]), minlength=len(pos)).astype(float)
        scale = np.where(count > 1, 1.0 / np.sqrt(np.maximum(count, 1.0)), 1.0)
        pos += move * scale[:, None]
        np.clip(pos[:, 0], lo[0], hi[0], out=pos[:, 0])
        np.clip(pos[:, 1], lo[1], hi[1], out=pos[:, 1])
    raise CurtainError(
        f"could not separate the parcels after {MAX_RELAX_ITERATIONS} relaxation sweeps: the "
        "curtain is too dense for discs of this diameter in the x-y plane; use fewer parcels, "
        "a wider curtain or a smaller diameter")


def place_parcels(n, profile, x0, width, diameter, rng):
    """Centres (n, 2) of non-overlapping discs inside the curtain (discs wholly inside
    [x0, x0+width] x [0, height]), parcel density per area proportional to alpha_p(y).
    Returns (positions, number of parcels that needed the relaxation pass, sweeps)."""
    r = 0.5 * diameter
    lo = np.array([x0 + r, r])
    hi = np.array([x0 + width - r, profile.height - r])
    if not (hi[0] > lo[0] and hi[1] > lo[1]):
        raise CurtainError(f"--width {width} / --height {profile.height}: the curtain must be "
                           f"larger than one particle (--diameter {diameter})")
    # stratified inverse-CDF sample of y: one parcel per equal-probability stratum
    u = (np.arange(n) + rng.uniform(0.0, 1.0, n)) / n
    y_target = profile.y_from_cumulative(lo[1], hi[1], u)
    x_target = rng.uniform(lo[0], hi[0], n)
    insertion = rng.permutation(n)

    # cell list of rows of height d spanning the curtain width (candidates span the width)
    nrows = int(math.floor((hi[1] - lo[1]) / diameter)) + 1
    rows = [[] for _ in range(nrows)]
    pos = np.empty((n, 2))
    crowded = []
    d2 = (diameter * (1.0 + GAP)) ** 2  # clearance so that written (rounded) values stay >= d
    k = CANDIDATES_PER_PARCEL
    for p in insertion:
        cand = np.empty((k, 2))
        cand[0] = x_target[p], y_target[p]
        cand[1:, 0] = rng.uniform(lo[0], hi[0], k - 1)
        cand[1:, 1] = np.clip(y_target[p] + rng.uniform(-r, r, k - 1), lo[1], hi[1])
        row = int((y_target[p] - lo[1]) / diameter)
        near = []
        for q in range(max(0, row - 2), min(nrows, row + 3)):
            near.extend(rows[q])
        if near:
            other = pos[near]
            dxy = cand[:, None, :] - other[None, :, :]
            dist2 = np.einsum("kmi,kmi->km", dxy, dxy).min(axis=1)
            free = np.nonzero(dist2 >= d2)[0]
            if len(free):
                choice = free[0]
            else:
                choice = int(np.argmax(dist2))
                crowded.append(p)
        else:
            choice = 0
        pos[p] = cand[choice]
        rows[min(nrows - 1, int((pos[p, 1] - lo[1]) / diameter))].append(p)
    sweeps = _relax(pos, diameter, lo, hi, rng) if crowded else 0
    return pos, len(crowded), sweeps


# ---- data file -----------------------------------------------------------------------------------

def write_data_file(path, pos, vel, diameter, density, box, title, comments=()):
    """LIGGGHTS data file: header, Atoms (atom-ID atom-type diameter density x y z) and
    Velocities (atom-ID vx vy vz omegax omegay omegaz). LIGGGHTS reads lines into a 256-byte
    buffer, so the title and each '#' comment line of the header are kept short."""
    head = [title] + [""] + [f"# {c}" for c in comments]
    if any(len(line) > 200 for line in head):
        raise CurtainError("internal: data-file header line longer than 200 characters")
    lines = head + ["", f"{len(pos)} atoms", "1 atom types", "",
                    f"{box[0]:.10g} {box[1]:.10g} xlo xhi",
                    f"{box[2]:.10g} {box[3]:.10g} ylo yhi",
                    f"{box[4]:.10g} {box[5]:.10g} zlo zhi", "", "Atoms", ""]
    for k, (x, y) in enumerate(pos, start=1):
        lines.append(f"{k} 1 {diameter:.10g} {density:.10g} {x:.12g} {y:.12g} 0")
    lines += ["", "Velocities", ""]
    for k, (vx, vy) in enumerate(vel, start=1):
        lines.append(f"{k} {vx:.12g} {vy:.12g} 0 0 0 0")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def make_curtain(args):
    """Build the curtain from parsed arguments; returns a dict of what was made."""
    # Beyond these the curtain is a typo, not a scene: the arrays would not fit in memory.
    max_parcels = 10_000_000
    if not 1 <= args.parcels <= max_parcels:
        raise CurtainError(f"--parcels {args.parcels}: must be in [1, {max_parcels}]")
    if args.seed < 0:
        raise CurtainError(f"--seed {args.seed}: must be >= 0")
    for name in ("width", "height", "diameter", "density", "nz", "g"):
        value = getattr(args, name)
        if not (value > 0.0 and math.isfinite(value)):
            raise CurtainError(f"--{name} {value}: must be a finite number > 0")
    for name in ("x0", "alpha_bottom", "alpha_top"):
        if not math.isfinite(getattr(args, name)):
            raise CurtainError(f"--{name.replace('_', '-')} {getattr(args, name)}: must be finite")
    if args.diameter < 1e-3 * args.width / math.sqrt(max_parcels):
        raise CurtainError(f"--diameter {args.diameter}: far below the parcel spacing any curtain "
                           f"of this width can have (the relaxation grid would not fit in memory)")
    xlo, xhi, ylo, yhi, zlo, zhi = args.box
    if not (xlo < xhi and ylo < yhi and zlo < zhi):
        raise CurtainError(f"--box {' '.join(map(str, args.box))}: need xlo<xhi, ylo<yhi, zlo<zhi")
    if not (zlo < 0.0 < zhi):
        raise CurtainError(f"--box: zlo {zlo} < 0 < zhi {zhi} is required (2-D atoms sit at z = 0)")
    if not (xlo <= args.x0 and args.x0 + args.width <= xhi and ylo <= 0.0 and args.height <= yhi):
        raise CurtainError(
            f"curtain [{args.x0}, {args.x0 + args.width}] x [0, {args.height}] is not inside "
            f"--box x [{xlo}, {xhi}] y [{ylo}, {yhi}]")
    profile = FreeFallProfile(args.height, args.alpha_bottom, args.alpha_top, args.g)

    n = args.parcels
    disc = math.pi * args.diameter ** 2 / 4.0
    mean_alpha = float(profile.alpha_integral(0.0, args.height)) / args.height
    area_fraction_mean = n * disc / (args.width * args.height)
    area_fraction_peak = area_fraction_mean * args.alpha_top / mean_alpha
    if area_fraction_mean > MEAN_AREA_FRACTION_LIMIT or area_fraction_peak > PEAK_AREA_FRACTION_LIMIT:
        raise CurtainError(
            f"--parcels {n}: too dense for non-overlapping discs of diameter {args.diameter} m in "
            f"the {args.width} x {args.height} m curtain plane: in-plane area fraction "
            f"N*pi*d^2/4/(width*height) = {area_fraction_mean:.3f} (limit {MEAN_AREA_FRACTION_LIMIT}),"
            f" {area_fraction_peak:.3f} at the top where alpha_p is largest (limit "
            f"{PEAK_AREA_FRACTION_LIMIT}); use fewer parcels or a wider curtain")

    rng = np.random.default_rng(args.seed)
    pos, crowded, sweeps = place_parcels(n, profile, args.x0, args.width, args.diameter, rng)
    order = np.lexsort((pos[:, 0], pos[:, 1]))  # IDs by increasing height, then x
    pos = pos[order]
    vel = np.zeros_like(pos)
    vel[:, 1] = -profile.speed(pos[:, 1])

    v_p = math.pi * args.diameter ** 3 / 6.0
    fifth = args.height / 5.0
    counts = np.histogram(pos[:, 1], bins=5, range=(0.0, args.height))[0]
    alpha_realised = counts * args.nz * v_p / (args.width * fifth)
    alpha_profile = np.array([profile.alpha_integral(k * fifth, (k + 1) * fifth) / fifth
                              for k in range(5)])
    n_profile = profile_parcel_count(profile, args.width, args.diameter, args.nz)

    title = f"LIGGGHTS data file (atom_style granular, dimension 2): curtain of {n} parcels"
    comments = [
        f"make_curtain.py --parcels {n} --seed {args.seed} --x0 {args.x0:g} "
        f"--width {args.width:g} --height {args.height:g}",
        f"  --diameter {args.diameter:g} --density {args.density:g} --nz {args.nz:g} "
        f"--alpha-bottom {args.alpha_bottom:g} --alpha-top {args.alpha_top:g} --g {args.g:g}",
        f"  --box {' '.join(f'{b:g}' for b in args.box)}",
        f"v_top {profile.v_top:.6g} m/s, v_bottom {profile.v_bottom:.6g} m/s; IDs by increasing y",
        "2-D LIGGGHTS may give disc masses pi r^2 rho: set the sphere mass in the input script",
    ]
    write_data_file(args.out, pos, vel, args.diameter, args.density, args.box, title,
                    comments)
    return dict(n=n, pos=pos, vel=vel, profile=profile, alpha_realised=alpha_realised,
                alpha_profile=alpha_profile, n_profile=n_profile, crowded=crowded, sweeps=sweeps,
                area_fraction_mean=area_fraction_mean, area_fraction_peak=area_fraction_peak)


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="make_curtain.py", description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--parcels", type=int, required=True, help="number of parcels N")
    ap.add_argument("--out", required=True, help="LIGGGHTS data file to write")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    ap.add_argument("--x0", type=float, default=0.0, help="left edge of the curtain [m]")
    ap.add_argument("--width", type=float, default=0.024, help="curtain width [m]")
    ap.add_argument("--height", type=float, default=0.2, help="curtain height = slot height [m]")
    ap.add_argument("--diameter", type=float, default=0.0009, help="particle diameter [m]")
    ap.add_argument("--density", type=float, default=2460.0, help="particle density [kg/m^3]")
    ap.add_argument("--nz", type=float, default=1447.0,
                    help="real particles per parcel per metre of depth (only for the alpha_p report)")
    ap.add_argument("--alpha-bottom", type=float, default=0.24, help="alpha_p at y = 0")
    ap.add_argument("--alpha-top", type=float, default=0.58, help="alpha_p at y = height")
    ap.add_argument("--g", type=float, default=9.81, help="gravity [m/s^2]")
    ap.add_argument("--box", type=float, nargs=6, default=[-1.0, 1.0, 0.0, 0.2, -0.0005, 0.0005],
                    metavar=("XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"),
                    help="simulation box = gas domain (default -1 1 0 0.2 -0.0005 0.0005)")
    return ap.parse_args(argv)


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        made = make_curtain(args)
    except CurtainError as err:
        print(f"make_curtain.py: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:
        print(f"make_curtain.py: error: --out {args.out}: {err.strerror}", file=sys.stderr)
        return 2
    prof = made["profile"]
    fifths = " ".join(f"{a:.3f}" for a in made["alpha_realised"])
    wanted = " ".join(f"{a:.3f}" for a in made["alpha_profile"])
    print(f"make_curtain: {made['n']} parcels -> {args.out} (seed {args.seed}); "
          f"alpha_p = n_z*V_p*parcels/area by fifth of height, bottom->top: {fifths} "
          f"(profile {wanted}; profile needs N = {made['n_profile']:.0f} at n_z = {args.nz:g}, "
          f"scale {made['n'] / made['n_profile']:.4f}); "
          f"v_top = {prof.v_top:.4f} m/s, v_bottom = {prof.v_bottom:.4f} m/s; "
          f"in-plane area fraction {made['area_fraction_mean']:.3f} mean, "
          f"{made['area_fraction_peak']:.3f} top; relaxed {made['crowded']} parcels in "
          f"{made['sweeps']} sweeps")
    return 0


if __name__ == "__main__":
    sys.exit(main())
