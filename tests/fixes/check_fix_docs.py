#!/usr/bin/env python3
"""The gas fixes' documentation against the fixes themselves.

1. Every line of the "Examples" block of docs/fixes/gas_*.md, and the block of
   docs/liggghts_fixes.md, runs in liggghts_cfddem: one parcel, 10 steps, no ERROR, exit 0.
   Lines of a block that define the same fix ID are alternatives; each is run with the latest
   earlier definition of every other ID of its block (a property/atom, the field), and with a
   prescribed field `gas` when the block defines none.
2. The keywords each style takes (listed by its "unknown keyword" error) are the keywords its
   page's "Syntax" section documents: every accepted keyword is documented there (`kw ...` or
   [kw ...]), and every bracketed optional keyword `[kw ...]` of its usage lines is accepted.

Usage: check_fix_docs.py LIGGGHTS_CFDDEM DOCS_DIR
"""
import pathlib
import re
import subprocess
import sys
import tempfile

# The one-parcel box of the bad-argument tests, up to its gas field.
BAD_ARGUMENT_SCRIPT = pathlib.Path(__file__).resolve().parent / "inputs" / "in.bad_argument"
PREAMBLE = (BAD_ARGUMENT_SCRIPT.read_text().split("\nfix             gas ")[0] +
            "\nfix integr all nve/sphere\n")
assert "${bad}" not in PREAMBLE, f"{BAD_ARGUMENT_SCRIPT}: no gas field line to stop at"
DEFAULT_FIELD = "fix gas all gas/field/prescribed u 302.4 0 0 p 308900 T 419"

# A style, and the arguments before its keywords, to provoke its "unknown keyword" error.
STYLE_PREFIX = {
    "gas/drag": "gas",
    "gas/pressure_gradient": "gas",
    "gas/heat/gunn": "gas cp 840",
    "gas/field/prescribed": "u 1 0 0 p 1e5 T 300",
    "gas/field/external": "",
}


def run(exe, lines, workdir):
    script = workdir / "in.doc"
    script.write_text(PREAMBLE + "\n".join(lines) + "\nrun 10\n")
    result = subprocess.run([exe, "-in", str(script), "-log", "none", "-echo", "none"],
                            cwd=workdir, capture_output=True, text=True, errors="replace",
                            timeout=60)
    return result.returncode, result.stdout + result.stderr


def section(text, title):
    match = re.search(r"^## " + title + r"\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    return match.group(1) if match else ""


def code_lines(text):
    """The LIGGGHTS commands of the ``` blocks of `text`, trailing comments dropped."""
    blocks = re.findall(r"^```\n(.*?)^```", text, re.S | re.M)
    return [[line.split("#")[0].strip() for line in block.splitlines() if line.strip()]
            for block in blocks]


def fix_id(line):
    words = line.split()
    return words[1] if words[0] == "fix" else None


def example_runs(block):
    """(line, script lines) for each line of one example block."""
    for k, line in enumerate(block):
        context = {}
        for earlier in block[:k]:
            if fix_id(earlier) != fix_id(line) or fix_id(earlier) is None:
                key = fix_id(earlier) or earlier
                context.pop(key, None)  # in the order of the latest definitions
                context[key] = earlier
        lines = list(context.values())
        defines_gas = "gas" in context or fix_id(line) == "gas"
        if not defines_gas:
            lines.insert(0, DEFAULT_FIELD)
        yield line, lines + [line]


def accepted_keywords(exe, style, workdir):
    line = f"fix probe all {style} {STYLE_PREFIX[style]} no_such_keyword 1"
    code, output = run(exe, [DEFAULT_FIELD, line], workdir)
    match = re.search(r"unknown keyword 'no_such_keyword' \(this fix takes ([^)]*)\)", output)
    if code == 0 or not match:
        return None, output
    return set(re.split(r", | and ", match.group(1))), output


def main():
    exe, docs = str(pathlib.Path(sys.argv[1]).resolve()), pathlib.Path(sys.argv[2])
    failures, checked = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        workdir = pathlib.Path(tmp)
        pages = sorted((docs / "fixes").glob("gas_*.md"))
        blocks = [(p.name, b) for p in pages for b in code_lines(section(p.read_text(), "Examples"))]
        blocks += [("liggghts_fixes.md", b) for b in code_lines(
            (docs / "liggghts_fixes.md").read_text()) if all(l.startswith("fix ") for l in b)]
        for page, block in blocks:
            for line, lines in example_runs(block):
                code, output = run(exe, lines, workdir)
                checked += 1
                if code != 0 or "ERROR" in output:
                    errors = [l for l in output.splitlines() if "ERROR" in l]
                    failures.append(f"{page}: example '{line}' fails (exit {code}): {errors}")

        for page in pages:
            syntax = section(page.read_text(), "Syntax")
            usage = [l for b in code_lines(syntax) for l in b]
            styles = [w.split()[3] for w in usage if w.startswith("fix ID group-ID ")]
            if not styles or any(style not in STYLE_PREFIX for style in styles):
                failures.append(f"{page.name}: Syntax names no gas fix style or an unknown one: {styles}")
            union = set()
            for style in styles:
                accepted, output = accepted_keywords(exe, style, workdir)
                if accepted is None:
                    failures.append(f"{style}: no 'this fix takes' list in its error: {output[-400:]}")
                    continue
                union |= accepted
                for keyword in sorted(accepted):
                    checked += 1
                    if not re.search(r"[\[`]" + re.escape(keyword) + r"\b", syntax):
                        failures.append(f"{page.name}: {style} takes '{keyword}', its Syntax "
                                        "section does not document it")
            # "[keyword value ...]" stands for the bulleted keywords.
            for keyword in sorted(set(re.findall(r"\[(\w+) ", " ".join(usage))) - {"keyword"}):
                checked += 1
                if union and keyword not in union:
                    failures.append(f"{page.name}: Syntax documents '[{keyword} ...]', which "
                                    f"{' / '.join(styles)} does not take")
    for failure in failures:
        print("FAIL:", failure)
    print(f"{checked} checks, {len(failures)} failures")
    return 1 if failures or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
