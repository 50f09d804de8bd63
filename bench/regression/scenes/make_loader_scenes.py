#!/usr/bin/python3
"""Writes the loader cases' scenes: the SPLASH-2 room (scenes/data/splash-room.json) as
OBJ + MTL and as MGF, so that the regression check loads the same geometry through each
loader. MGF has no RGB: its materials are grey (the mean reflectance) and its emission is
given as luminous exitance (ed = 179 lm/W x E), which hrad's MGF loader turns back into E.
Run from anywhere: /usr/bin/python3 bench/regression/scenes/make_loader_scenes.py"""
import json
import os

here = os.path.dirname(os.path.abspath(__file__))
src = os.path.join(here, "..", "..", "..", "scenes", "data", "splash-room.json")
scene = json.load(open(src))
mats = scene["materials"]
header = "# The SPLASH-2 room (scenes/data/splash-room.json), written by make_loader_scenes.py\n"

with open(os.path.join(here, "splash-room.mtl"), "w") as f:
    f.write(header)
    for name, m in mats.items():
        f.write(f"newmtl {name}\nKd {' '.join(repr(x) for x in m['reflectance'])}\n")
        if any(m.get("emission", [0, 0, 0])):
            f.write(f"Ke {' '.join(repr(x) for x in m['emission'])}\n")

with open(os.path.join(here, "splash-room.obj"), "w") as f:
    f.write(header + "mtllib splash-room.mtl\n")
    n = 0
    for s in scene["surfaces"]:
        f.write(f"o {s['name']}\nusemtl {s['material']}\n")
        for v in s["vertices"]:
            f.write(f"v {v[0]!r} {v[1]!r} {v[2]!r}\n")
        f.write("f " + " ".join(str(n + i + 1) for i in range(len(s["vertices"]))) + "\n")
        n += len(s["vertices"])

with open(os.path.join(here, "splash-room.mgf"), "w") as f:
    f.write(header)
    for name, m in mats.items():
        rho = sum(m["reflectance"]) / 3
        e = sum(m.get("emission", [0, 0, 0])) / 3
        f.write(f"m {name} =\n\tc\n\trd {rho!r}\n")
        if e > 0:
            f.write(f"\ted {179.0 * e!r}\n")
    for s in scene["surfaces"]:
        f.write(f"o {s['name']}\nm {s['material']}\n")
        names = []
        for i, v in enumerate(s["vertices"]):
            names.append(f"{s['name']}.{i}")
            f.write(f"v {names[-1]} =\n\tp {v[0]!r} {v[1]!r} {v[2]!r}\n")
        f.write("f " + " ".join(names) + "\no\n")
