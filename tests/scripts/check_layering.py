#!/usr/bin/python3
"""The folder layout is the architecture: checks every #include against it.

  cfd/                   the gas solver: no LIGGGHTS header, nothing of coupling/, liggghts_fixes/,
                         driver/
  liggghts_fixes/        the fixes: nothing of cfd/, coupling/, driver/ (the gas only through
                         gas_field.h)
  liggghts_fixes/models/ the correlations, plain C++: no LIGGGHTS header either
  coupling/              where the two meet: nothing of driver/

run: /usr/bin/python3 tests/scripts/check_layering.py LIGGGHTS_INCLUDE_DIR [ROOT]
Exit status 0: no violation; 1: each violation printed as file:line.
"""
import re
import sys
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
SOURCES = (".cpp", ".h", ".hpp")


def forbidden_includes(folder, liggghts_headers):
    """The rule of a source folder: a predicate on an included path, and why it is wrong."""
    ours = lambda *tops: lambda path: path.split("/")[0] in tops
    liggghts = lambda path: path in liggghts_headers
    if folder.startswith("cfd"):
        return [(ours("coupling", "liggghts_fixes", "driver"), "cfd/ knows nothing of the others"),
                (liggghts, "cfd/ knows nothing of LIGGGHTS")]
    if folder.startswith("liggghts_fixes/models"):
        return [(ours("cfd", "coupling", "driver"), "the fixes know nothing of the gas solver"),
                (liggghts, "the correlations are plain C++")]
    if folder.startswith("liggghts_fixes"):
        return [(ours("cfd", "coupling", "driver"), "the fixes know nothing of the gas solver")]
    if folder.startswith("coupling"):
        return [(ours("driver"), "coupling/ is a library the driver uses")]
    return []


def violations(root, liggghts_headers):
    found = []
    for top in ("cfd", "liggghts_fixes", "coupling"):
        for path in sorted((root / top).rglob("*")):
            if path.suffix not in SOURCES:
                continue
            rules = forbidden_includes(path.parent.relative_to(root).as_posix(), liggghts_headers)
            for number, line in enumerate(path.read_text().splitlines(), 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                for is_forbidden, why in rules:
                    if is_forbidden(match.group(1)):
                        found.append(f"{path.relative_to(root)}:{number}: includes "
                                     f"{match.group(1)}: {why}")
    return found


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    include_dir = Path(sys.argv[1])
    root = Path(sys.argv[2]) if len(sys.argv) == 3 else Path(__file__).resolve().parents[2]
    liggghts_headers = {p.name for p in include_dir.glob("*.h")}
    if "lammps.h" not in liggghts_headers:
        sys.exit(f"check_layering: no LIGGGHTS headers in {include_dir}")
    found = violations(root, liggghts_headers)
    for line in found:
        print(line)
    print(f"check_layering: {len(found)} violation(s)")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
