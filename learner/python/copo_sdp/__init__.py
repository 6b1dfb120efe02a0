"""copo_sdp: the self-driven particle scenes (Roundabout, Intersection, Tollgate, Bottleneck,
Parking Lot) as a PettingZoo-style parallel environment and a vectorised batch API, and trained
CoPO populations, from Python. The simulation runs in C++ (copo_sdp._core)."""
from ._core import ConfigError, scene_names
from .parallel_env import TERMINATIONS, ParallelEnv, parallel_env
from .policy import Policy, load_policy
from .spaces import Box, CompatBox
from .vector_env import VectorEnv

__all__ = ["ConfigError", "scene_names", "TERMINATIONS", "ParallelEnv", "parallel_env", "Policy",
           "load_policy", "Box", "CompatBox", "VectorEnv"]
