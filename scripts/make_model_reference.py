"""Store the old hand-coded model's kinematics of the paper's example as a test fixture.

Run once, at commit f4598ba (the last commit with the hand-coded ``ThreeBranchManipulator``),
from the repository root::

    python scripts/make_model_reference.py

It writes ``tests/data/example_model_reference.npz``: 1,000 poses drawn uniformly from the
study's default workspace and 200 from a wider box (seeded), the old model's reachability mask
of every pose, and, at the reachable poses, its branch Jacobians, parallel Jacobians, joint
angles, and at the first 100 of them the ``p_r`` and ``R_r`` of every default backup
location on every branch.
``tests/test_model.py`` compares the general (description-based) model with these numbers.
The script needs the old class, so it no longer runs after that commit; it is kept as the
record of how the file was made.
"""

import numpy as np

from ftjam.model import ThreeBranchManipulator, default_backup_locations
from ftjam.study import DEFAULT_WORKSPACE

rng = np.random.default_rng(20260101)
inner = rng.uniform(DEFAULT_WORKSPACE.low, DEFAULT_WORKSPACE.high, size=(1000, 6))
wide_low = np.array([-30.0, -30.0, -30.0, -0.2, -0.2, 0.2])
wide_high = np.array([30.0, 30.0, 30.0, 0.2, 0.2, 0.7])
wide = rng.uniform(wide_low, wide_high, size=(200, 6))
poses = np.concatenate([inner, wide])
model = ThreeBranchManipulator()
reachable = model.reachable(poses)
branch_reachable = model.reachable(poses, per_branch=True)
ok = poses[reachable]
few = ok[:100]  # the backup locations at the first 100 reachable poses
locations = default_backup_locations()
p_r = np.stack(
    [np.stack([loc.p_r(model, few, b) for b in range(3)], 1) for loc in locations], 1
)  # (n, n_locations, 3, 3)
R_r = np.stack(
    [np.stack([loc.R_r(model, few, branch=b) for b in range(3)], 1) for loc in locations], 1
)  # (n, n_locations, 3, 3, 3)
np.savez_compressed(
    "tests/data/example_model_reference.npz",
    poses=poses,
    reachable=reachable,
    branch_reachable=branch_reachable,
    branch_jacobians=model.branch_jacobians(ok),
    parallel_jacobian=model.parallel_jacobian(ok),
    joint_angles=model.inverse_kinematics(ok),
    location_names=np.array([loc.name for loc in locations]),
    p_r=p_r,
    R_r=R_r,
)
print(f"{len(poses)} poses, {int(reachable.sum())} reachable")
