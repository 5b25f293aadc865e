"""Voronoi poles of surface samples: medial-axis estimates and normal directions."""

from ._poles import Poles, compute_poles
from ._voronoi import circumcentres

__all__ = ["Poles", "circumcentres", "compute_poles"]
from ._bad_poles import POLICIES, BadPoles, check_threshold, flag_bad_poles, kept_pole_indices
from ._compat import COMPAT, PoleCount, count_poles, pole_counter
from ._merge import merge_poles, pole_feature_sizes

__all__ += ["BadPoles", "COMPAT", "POLICIES", "PoleCount", "check_threshold", "count_poles",
            "flag_bad_poles", "kept_pole_indices", "merge_poles", "pole_counter",
            "pole_feature_sizes"]
