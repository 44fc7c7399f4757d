"""CSV files and paths."""

import os

import numpy as np

from .case import Case


def csv_case(rng, directory):
    roll = rng.randrange(14)
    path = os.path.join(directory, f"fuzz_{rng.randrange(10 ** 9)}.csv")
    good = "# comment\nwavelength_nm,value\n380,0.5\n500,0.7\n780,0.2\n"
    content, expect = None, "either"
    if roll == 0:
        content = good.encode()
        expect = "accept"
    elif roll == 1:
        content = good.encode().replace(b"0.7", b"\xff\xfe")
        expect = "reject"
    elif roll == 2:
        content = b"\xef\xbb\xbf" + good.encode().replace(b"\n", b"\r\n")
        expect = "accept"
    elif roll == 3:
        content = good.encode().replace(b"500", b"300")
        expect = "reject"
    elif roll == 4:
        content = b"wavelength_nm,value\n380,nan\n400,1e400\n"
        expect = "reject"
    elif roll == 5:
        content = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 400)))
    elif roll == 6:
        content = b""
        expect = "reject"
    elif roll == 7:
        content = ("wavelength_nm,value\n" + "\n".join(f"{380 + i * 0.001},{i}" for i in range(20000))).encode()
        expect = "accept"
    elif roll == 8:
        path = directory  # a directory
        expect = "reject"
    elif roll == 9:
        path = os.path.join(directory, "missing.csv")
        expect = "reject"
    elif roll == 10:
        path = directory + "/a\0b.csv"
        expect = "reject"
    elif roll == 11:
        path = os.path.join(directory, "huge.csv")
        if not os.path.exists(path):
            with open(path, "wb") as stream:
                stream.truncate(80 << 20)  # sparse: 80 MiB of NUL bytes, above the 64 MiB limit
        content = None
        expect = "reject"
    elif roll == 12:
        path = "/dev/zero"
        expect = "reject"
    else:
        content = good.encode().replace(b"wavelength_nm,value", b"wavelength_nm,value,extra")
        expect = "reject"
    via = rng.choice(["read_csv", "spectrum", "parse_csv"])
    if via == "parse_csv" and (content is None or roll in (8, 9, 10, 12)):
        via = "read_csv"
    column = rng.choice([None, "value", "nope"])
    if column == "nope" and via == "spectrum" and expect == "accept":
        expect = "reject"

    def run(core):
        if content is not None:
            with open(path, "wb") as stream:
                stream.write(content)
        if via == "read_csv":
            return core.read_csv(path)
        if via == "parse_csv":
            return core.parse_csv(content.decode("utf-8", "surrogateescape"), "fuzz.csv")
        desc = {"kind": "csv", "path": path}
        if column:
            desc["column"] = column
        return core.spectrum_values(desc, np.array([400.0, 500.0]))

    return Case("csv", f"csv {roll} via {via}", run, expect, (path[:20], "path", "fuzz.csv", "column", "text", "CSV", "csv"))


