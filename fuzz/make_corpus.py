#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora (fuzz/corpus/<target>/) and the scenario target's
dictionary (fuzz/scenario.dict) from the repository's scenarios, the schema and a small run.

usage: make_corpus.py ICEDEM   (the program of a normal build; it runs two short runs)
The corpus is kept in the repository; run this again when the formats change."""
import pathlib
import re
import shutil
import struct
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
FUZZ = ROOT / "fuzz"
icedem = sys.argv[1]


def corpus(target):
    d = FUZZ / "corpus" / target
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    return d


# scenario: every scenario file, and some with --set overrides after the "#--set" line
d = corpus("scenario")
for p in sorted([*ROOT.glob("scenarios/*.toml"), *ROOT.glob("scenarios/benchmarks/*.toml"),
                 ROOT / "tests/data/tiny-cone.toml"]):
    (d / f"{p.parent.name}-{p.name}").write_bytes(p.read_bytes())
tiny = (ROOT / "tests/data/tiny-cone.toml").read_text()
(d / "tiny-sets.toml").write_text(tiny + "\n#--set\nice.packing=\"random\"\nbond.strength=\"1.5 MPa\"\n"
                                  "structure.velocity=\"20 cm/s\"\nrun.duration=\"10 ms\"\n")
(d / "tiny-weibull.toml").write_text(tiny + "\n#--set\nbond.strength_distribution=\"weibull\"\n"
                                     "bond.weibull_modulus=5\nstructure.lateral_scatter=\"16 mm\"\n")

# dictionary: the schema's keys (each part and the whole), its sections, units and names
text = subprocess.run([icedem, "schema", "--markdown"], capture_output=True, text=True,
                      check=True).stdout
keys = sorted(set(re.findall(r"^\| `([a-z_.]+)`", text, re.M)))
words = set()
for k in keys:
    parts = k.split(".")
    words.add(f"[{parts[0]}]")
    words.add(parts[-1] + " = ")
    words.add(k + "=")
units = ["m", "cm", "mm", "km", "m/s", "cm/s", "mm/s", "km/h", "kn", "s", "ms", "us", "min", "h",
         "Pa", "kPa", "MPa", "GPa", "N/m", "kN/m", "MN/m", "N/mm", "kg/m^3", "kg/m3", "g/cm^3",
         "g/cm3", "deg", "m/s^2", "m/s2", "Hz", "kHz"]
words.update(f'" {u}"' for u in units)
words.update(['"square"', '"hexagonal"', '"random"', '"sphere"', '"solid"', '"free"', '"roller"',
              '"held"', '"cone"', '"cylinder"', '"plane"', '"mesh"', '"rod"', '"constant"',
              '"weibull"', '"normal"', '"ice_structure"', '"three_point_bending"', "true",
              "false", "nan", "inf", "-inf", "1e308", "5e-324", "[structure.", "#--set\n",
              '"built-in:fit.json"', "[provenance]"])
with open(FUZZ / "scenario.dict", "w") as f:
    f.write("# libFuzzer dictionary of the scenario format (fuzz/make_corpus.py): the schema's\n"
            "# keys, sections, units and names\n")
    for k, w in enumerate(sorted(words)):
        esc = w.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\x0A")
        f.write(f'w{k}="{esc}"\n')

# stl: a tetrahedron, ASCII and binary (and binary whose header starts with "solid")
tri = [((0, 0, 0), (1, 0, 0), (0, 1, 0)), ((0, 0, 0), (0, 0, 1), (1, 0, 0)),
       ((0, 0, 0), (0, 1, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1), (0, 1, 0))]
d = corpus("stl")
lines = ["solid tetra"]
for a, b, c in tri:
    lines += ["  facet normal 0 0 0", "    outer loop",
              *(f"      vertex {x} {y} {z}" for x, y, z in (a, b, c)), "    endloop",
              "  endfacet"]
(d / "ascii.stl").write_text("\n".join(lines + ["endsolid tetra", ""]))
for name, header in (("binary.stl", b"binary tetra"), ("binary-solid.stl", b"solid tetra")):
    body = header.ljust(80, b" ") + struct.pack("<I", len(tri))
    for t in tri:
        body += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v) for v in t) + b"\0\0"
    (d / name).write_bytes(body)

# records and checkpoint: a small run of the tiny case (the checkpoint target's own sheet)
with tempfile.TemporaryDirectory() as tmp:
    out = pathlib.Path(tmp) / "run"
    subprocess.run([icedem, "run", ROOT / "tests/data/tiny-cone.toml", "--out", out, "--quiet",
                    "--duration", "0.06", "--set", "ice.length=0.2", "--set", "ice.width=0.15",
                    "--set", "run.threads=1", "--set", "output.snapshot_interval=0",
                    "--set", "analysis.lowpass_frequency=0"], check=True)
    d = corpus("checkpoint")
    (d / "tiny.bin").write_bytes((out / "checkpoint.bin").read_bytes())
    big = pathlib.Path(tmp) / "big"
    subprocess.run([icedem, "run", ROOT / "tests/data/tiny-cone.toml", "--out", big, "--quiet",
                    "--duration", "0.25", "--set", "output.snapshot_interval=0"], check=True)
    d = corpus("records")
    forces = (big / "forces.csv").read_text().splitlines(keepends=True)
    breaks = (big / "breaks.csv").read_text().splitlines(keepends=True)
    peaks = (big / "peaks.csv").read_bytes()
    (d / "forces").write_bytes(b"\0" + "".join(forces[:40]).encode())
    (d / "forces-cone").write_bytes(b"\1" + "".join(forces[:40]).encode())
    (d / "breaks").write_bytes(b"\2" + "".join(breaks[:20]).encode())
    (d / "peaks").write_bytes(b"\3" + peaks)

# reference: the HSVA reference file and a minimal one
d = corpus("reference")
(d / "hsva-1010.toml").write_bytes((ROOT / "scenarios/reference/hsva-1010.toml").read_bytes())
(d / "minimal.toml").write_text("[measured]\nmax_force_N = 90.0\nmean_peak_force_N = 60.0\n")
print("corpora and dictionary written under", FUZZ)
