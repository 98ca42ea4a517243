#!/usr/bin/env python3
"""The library's folders are layers: a file may include its own folder and the layers below it,
never one above or beside it (no include cycle between folders). Bottom to top:

  math         vectors, quaternions, hashing
  core         the particle and bond stores, the rule for parallel loops
  models       the pure laws: contact, parallel bond, damping, water
  geometry     structure shapes and structures   |  neighbor   cell grid, candidate pairs
  engine       the Simulation (the step) and its time step
  io           file formats: snapshots, checkpoints, STL, records, atomic writes, output folders
               |  generate   sheet generators, bonding, the benchmark scene
  calibration  the three-point bending test, its beam theory, the strength fit
  scenario     scenario files (schema, reading, the resolved file) and the model builder
  analysis     the ice-load analysis
  run          the drivers: the ice run, the bending run, the calibration sweep

usage: check-layers.py [SRC_DIR]   (default: src/icedem beside this script); exits 1 on a breach.
"""
import os
import re
import sys

LAYERS = [["math"], ["core"], ["models"], ["geometry", "neighbor"], ["engine"], ["io", "generate"],
          ["calibration"], ["scenario"], ["analysis"], ["run"]]
RANK = {folder: k for k, group in enumerate(LAYERS) for folder in group}
INCLUDE = re.compile(r'#include\s+"icedem/([a-z_]+)/')

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..",
                                                          "src", "icedem")
breaches = []
for folder in sorted(os.listdir(root)):
    path = os.path.join(root, folder)
    if not os.path.isdir(path):
        continue
    if folder not in RANK:
        breaches.append(f"{folder}/: a folder without a layer (add it to {__file__})")
        continue
    for name in sorted(os.listdir(path)):
        with open(os.path.join(path, name), encoding="utf-8") as f:
            for line_no, line in enumerate(f, 1):
                m = INCLUDE.match(line.strip())
                if not m or m.group(1) == folder:
                    continue
                target = m.group(1)
                if target not in RANK or RANK[target] >= RANK[folder]:
                    breaches.append(f"{folder}/{name}:{line_no}: includes {target}/, which is not "
                                    f"below {folder}/")
for b in breaches:
    print(b)
print("FAIL" if breaches else "PASS: every include goes down the layers")
sys.exit(1 if breaches else 0)
