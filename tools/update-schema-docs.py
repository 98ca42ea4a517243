#!/usr/bin/env python3
"""Writes the key tables of `icedem schema --markdown` into docs/scenario-format.md, between
their <!-- schema:begin NAME --> and <!-- schema:end NAME --> markers (the tests compare them).

usage: tools/update-schema-docs.py ICEDEM_BINARY"""
import pathlib
import re
import subprocess
import sys

doc = pathlib.Path(__file__).resolve().parent.parent / "docs" / "scenario-format.md"
tables = subprocess.run([sys.argv[1], "schema", "--markdown"], check=True, capture_output=True,
                        text=True).stdout
blocks = dict(re.findall(r"(<!-- schema:begin (\S+) -->.*?<!-- schema:end \2 -->)", tables,
                         re.S)[i][::-1] for i in range(tables.count("schema:begin")))
text = doc.read_text(encoding="utf-8")
for name, block in blocks.items():
    pattern = re.compile(rf"<!-- schema:begin {re.escape(name)} -->.*?<!-- schema:end "
                         rf"{re.escape(name)} -->", re.S)
    if not pattern.search(text):
        sys.exit(f"{doc}: no markers for the table '{name}'")
    text = pattern.sub(lambda _m: block, text)
doc.write_text(text, encoding="utf-8")
