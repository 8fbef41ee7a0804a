"""The plain Python objects cbostm's functions return (dataclasses, read-only).

They hold copies: nothing in them refers to the library's memory, so they can be kept, pickled or
compared field by field. Poses are 4x4 float64 numpy arrays (p_W = W_T_O @ p_O); angles are in
degrees, lengths in metres, as everywhere in cbostm.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

__all__ = ["FrameData", "ObjectResult", "Pose", "Visibility", "TemplateInfo", "SiteObject", "Robot",
           "Observation", "Alert", "MapObject", "MapCounts"]


def _number(x: float) -> Optional[float]:
    """A number as cboscan's JSON writes it: non-finite numbers are null."""
    return x if math.isfinite(x) else None


@dataclass(frozen=True, eq=False)
class FrameData:
    """A frame file as cbostm.read_frame reads it: points H x W x 3 (organised) or N x 3, float32,
    in the sensor frame [m], NaN for no return; W_T_S the file's sensor pose (4x4; identity when the
    file has none); stamp [s since the epoch] and intrinsics (dict) where the file gives them."""
    points: np.ndarray = field(repr=False)
    W_T_S: np.ndarray
    source: str
    stamp: Optional[float] = None
    intrinsics: Optional[Dict[str, float]] = None

    def __repr__(self) -> str:
        shape = " x ".join(map(str, self.points.shape))
        return (f"FrameData({self.source!r}: points {shape} {self.points.dtype}, "
                f"sensor at {np.round(self.W_T_S[:3, 3], 3).tolist()}, stamp={self.stamp}, intrinsics={self.intrinsics})")


@dataclass(frozen=True, eq=False)
class Pose:
    """Where an object is: W_T_O (4x4), its translation xyz [m] and roll, pitch, yaw [deg] as
    cboscan prints them, the share of points the reference explains (fitness, 0..1), the inliers'
    rmse [m], and the opening angle about the hinge [deg] for a hinged object (else None)."""
    W_T_O: np.ndarray = field(repr=False)
    xyz: Tuple[float, float, float]
    rpy: Tuple[float, float, float]
    fitness: float
    rmse: float
    angle: Optional[float] = None


@dataclass(frozen=True)
class Visibility:
    """What the frame saw of the area against what the templates saw (docs/method.md#visibility).
    cells counts the area's cells occupied / free / unseen; blocker_depth and blocker_gap [m] are
    None where nothing stood in front of the hidden cells."""
    cells: Dict[str, int]
    expected: int
    seen_share: float
    hidden_share: float
    out_of_view_share: float
    blocker_depth: Optional[float]
    blocker_gap: Optional[float]
    obstructed: bool

    def to_dict(self) -> Dict[str, Any]:
        """The "visibility" object of `cboscan classify --json`."""
        return {"cells": dict(self.cells), "expected": self.expected, "seen_share": _number(self.seen_share),
                "hidden_share": _number(self.hidden_share), "out_of_view_share": _number(self.out_of_view_share),
                "blocker_depth": self.blocker_depth, "blocker_gap": self.blocker_gap, "obstructed": self.obstructed}


@dataclass(frozen=True, eq=False)
class ObjectResult:
    """One object in one frame: the answer (label and its state), the templates' verdict (score,
    runner-up, rejection, points in the area), the pose where there is one, and what was seen.

    The attributes named as the keys of `cboscan classify --json` hold the same values (to_dict()
    gives that JSON object; to_json() the very line cboscan prints). The others: state (the site
    file's `states` of label), pose_status ("no_reference", "not_tried", "found", "not_found") and
    pose_reason (why there is no pose), shift (half cells along the area's x, y, z where the best
    template matched), reference_W_T_O (where the object's reference was recorded, or None).
    """
    file: str
    object: str
    model: str
    label: str
    state: str
    score: float
    runner_up: Optional[str]
    runner_up_score: float
    points: int
    best_match: str
    rejected: bool
    threshold: float
    label_from: str
    pose: Optional[Pose]
    visibility: Optional[Visibility]
    pose_status: str
    pose_reason: str
    shift: Tuple[int, int, int]
    reference_W_T_O: Optional[np.ndarray] = field(default=None, repr=False)
    json: str = field(default="", repr=False)

    def to_dict(self) -> Dict[str, Any]:
        """The JSON object of `cboscan classify --json` for this object: the same keys, in the same
        order, and the same values (at full precision; cboscan prints 10 significant digits)."""
        d: Dict[str, Any] = {
            "file": self.file, "object": self.object, "model": self.model, "label": self.label,
            "score": _number(self.score), "runner_up": self.runner_up,
            "runner_up_score": _number(self.runner_up_score), "points": self.points,
            "best_match": self.best_match, "rejected": self.rejected, "threshold": _number(self.threshold)}
        if self.pose is not None:
            d["pose"] = {"xyz": [_number(v) for v in self.pose.xyz], "rpy": [_number(v) for v in self.pose.rpy],
                         "fitness": _number(self.pose.fitness)}
            if self.pose.angle is not None:
                d["angle"] = _number(self.pose.angle)
        d["label_from"] = self.label_from
        d["visibility"] = None if self.visibility is None else self.visibility.to_dict()
        return d

    def to_json(self) -> str:
        """The line `cboscan classify --json` prints for this object, byte for byte."""
        return self.json


@dataclass(frozen=True)
class TemplateInfo:
    """One recorded template (docs/templates.md): its object and label, the robot and frame it was
    recorded from, when (ISO 8601 UTC), points in the area, occupied cells of all cells, its file
    and the reference cloud kept with it (None if none)."""
    object: str
    label: str
    robot: Optional[str]
    source: str
    recorded_at: str
    points: int
    occupied: int
    cells: int
    file: Optional[str]
    reference: Optional[str]


@dataclass(frozen=True, eq=False)
class SiteObject:
    """An object of the site file: its area (W_T_A, the box's pose, and size [m]), grid, labels in
    report order, and the state of each label (site file `states`)."""
    id: str
    model: str
    labels: List[str]
    states: Dict[str, str]
    W_T_A: np.ndarray
    size: Tuple[float, float, float]
    grid: Tuple[int, int, int]
    hinged: bool


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot of the site file: its sensor's pose on its base (R_T_S, 4x4), and the sensor's
    intrinsics (dict with width, height, fx, fy, cx, cy) and depth scale where the site gives them."""
    name: str
    R_T_S: np.ndarray
    intrinsics: Optional[Dict[str, float]]
    depth_scale: Optional[float]


@dataclass(frozen=True, eq=False)
class Observation:
    """One object in one frame as the semantic map keeps it (docs/semantic-map.md). stamp is in
    seconds since the Unix epoch; seen_share, hidden_share, blocker_depth are None where the frame
    could not tell."""
    id: int
    frame: str
    stamp: float
    robot: Optional[str]
    object: str
    model: str
    label: str
    state: str
    score: float
    runner_up: Optional[str]
    runner_up_score: float
    rejected: bool
    points: int
    truth: Optional[str]
    pose: Optional[Pose]
    seen_share: Optional[float]
    hidden_share: Optional[float]
    blocker_depth: Optional[float]


@dataclass(frozen=True)
class Alert:
    """An anomaly the map raised (and maybe cleared): kind, when (s since the epoch), by which robot,
    why, and the observations that raised and cleared it."""
    id: int
    object: str
    kind: str
    raised: float
    raised_robot: Optional[str]
    detail: str
    cleared: Optional[float]
    cleared_robot: Optional[str]
    cleared_detail: Optional[str]
    raised_by: List[int]
    cleared_by: List[int]


@dataclass(frozen=True, eq=False)
class MapObject:
    """The current state of one object in the map: its last observation and open alerts."""
    id: str
    model: str
    area: str
    expected_state: Optional[str]
    last: Optional[Observation]
    open_alerts: List[Alert]


@dataclass(frozen=True)
class MapCounts:
    """How much the map holds: frames processed and skipped, observations, alerts (open ones too)."""
    frames: int
    skipped: int
    observations: int
    alerts: int
    open_alerts: int
