#!/usr/bin/env python3
"""Adds the anomaly rules of the long run to the site file `cboscan synth --patrol` wrote.

Doors: every open_* label is the state `open`; door_101 must be closed at night (20:00-07:00),
other doors always. Windows must be closed, extinguishers present. confirm: 2 everywhere.
Usage: prepare_site.py SYNTH_SITE.yaml OUT_SITE.yaml
"""
import sys

import yaml

site = yaml.safe_load(open(sys.argv[1]))
for o in site["objects"]:
    if o["model"] == "door":
        o["states"] = {label: "open" for label in o["labels"] if label.startswith("open")}
        o["expect"] = {"state": "closed", "confirm": 2}
        if o["id"] == "door_101":
            o["expect"]["during"] = ["20:00-07:00"]
    elif o["model"] == "window":
        o["expect"] = {"state": "closed", "confirm": 2}
    elif o["model"] == "extinguisher":
        o["expect"] = {"state": "present", "confirm": 2}
with open(sys.argv[2], "w") as f:
    f.write("# The synthetic site with the long run's anomaly rules (tests/map/long_run/prepare_site.py).\n")
    yaml.safe_dump(site, f, sort_keys=False, default_flow_style=None)
