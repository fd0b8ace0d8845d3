"""Trajectory evaluation for pointwise_lio (ATE / RPE as evo computes them), numpy only."""
from .metrics import associate, evaluate, path_length, rpe_pairs_by_path, umeyama
from .tum import Trajectory, TrajectoryError, quat_to_rot, read_tum, rot_to_quat, write_tum

__all__ = ["associate", "evaluate", "path_length", "rpe_pairs_by_path", "umeyama", "Trajectory",
           "TrajectoryError", "quat_to_rot", "read_tum", "rot_to_quat", "write_tum"]
