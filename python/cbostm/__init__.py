"""cbostm from Python: is the door closed, is the extinguisher there?

The C++ library's one-frame API on numpy arrays and frame files, template recording and the
semantic map, with the answers as plain Python objects (cbostm.results). docs/python.md has the
whole API and an example::

    import cbostm, numpy as np
    site = cbostm.load_site("site.yaml")
    inspector = cbostm.Inspector(site, cbostm.TemplateStore("templates"))
    for r in inspector.inspect(points, W_T_S):   # points: N x 3 or H x W x 3 float32, not copied
        print(r.object, r.label, r.score)

Errors of the library raise cbostm.Error (a RuntimeError) with its message, naming the file.
"""
from __future__ import annotations

import os
from typing import List, Optional, Union

from ._cbostm import (Error, Inspector, SemanticMap, Site, TemplateStore, __version__, load_site,
                      read_frame, record)
from .results import (Alert, FrameData, MapCounts, MapObject, ObjectResult, Observation, Pose, Robot,
                      SiteObject, TemplateInfo, Visibility)

__all__ = ["Error", "Inspector", "SemanticMap", "Site", "TemplateStore", "load_site", "read_frame",
           "record", "classify_file", "FrameData", "ObjectResult", "Pose", "Visibility", "TemplateInfo", "SiteObject", "Robot",
           "Observation", "Alert", "MapObject", "MapCounts", "__version__"]

PathLike = Union[str, "os.PathLike[str]"]


def classify_file(frame_path: PathLike, site_path: PathLike, templates_dir: Optional[PathLike] = None,
                  **options) -> List[ObjectResult]:
    """One result per object in view of the frame file, as
    ``cboscan classify FRAME --site SITE --templates DIR --json`` prints them (templates_dir None:
    templates/ beside the site file). options are Inspector.inspect_file's: W_T_S, robot,
    base_pose, object, intrinsics, depth_scale, depth_convention. For many frames, make one
    Inspector and call inspect_file on each: the site and templates are then read once."""
    return Inspector(site_path, templates_dir).inspect_file(frame_path, **options)
