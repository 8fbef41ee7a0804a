#!/usr/bin/env python3
"""Adds the anomaly rules of the long run to the site file `cboscan synth --patrol` wrote.

Doors: every open_* label is the state `open`; door_101 must be closed at night (20:00-07:00),
other doors always. Windows must be closed, extinguishers present.

confirm: 3 everywhere. On these 320x240 frames an object is seen in the wrong state in 7 % (doors)
to 14-16 % (window, extinguisher) of the frames (docs/patrol.md). With such a rate p a run of `confirm`
wrong frames, which raises a false alarm or clears a true one early, comes about once in 1/p^confirm
observations: once in 40 (p = 16 %) with confirm: 2, once in 240 with confirm: 3. A change is then
reported at the third visit of its object (about 32 minutes after it was first seen), well inside
the hours the injected states last.
Usage: prepare_site.py SYNTH_SITE.yaml OUT_SITE.yaml
"""
import sys

import yaml

CONFIRM = 3

site = yaml.safe_load(open(sys.argv[1]))
for o in site["objects"]:
    if o["model"] == "door":
        o["states"] = {label: "open" for label in o["labels"] if label.startswith("open")}
        o["expect"] = {"state": "closed", "confirm": CONFIRM}
        if o["id"] == "door_101":
            o["expect"]["during"] = ["20:00-07:00"]
    elif o["model"] == "window":
        o["expect"] = {"state": "closed", "confirm": CONFIRM}
    elif o["model"] == "extinguisher":
        o["expect"] = {"state": "present", "confirm": CONFIRM}
with open(sys.argv[2], "w") as f:
    f.write("# The synthetic site with the long run's anomaly rules (tests/map/long_run/prepare_site.py).\n")
    yaml.safe_dump(site, f, sort_keys=False, default_flow_style=None)
